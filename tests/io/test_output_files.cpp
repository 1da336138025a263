// Outputs: a set of files replaced whole or not at all, a symbolic link written through, the temporaries of an
// interrupted process removed and its children ended.
#include <catch2/catch.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/interrupt.hpp"
#include "tests/scratch.hpp"

using namespace aerobpm;
using namespace aerobpm::testing;
namespace fs = std::filesystem;

TEST_CASE("an output set replaces all its files or none", "[io]") {
  const fs::path d = scratch("output_set");
  const std::string a = (d / "a.csv").string(), b = (d / "b.csv").string(), png = (d / "a.png").string();
  write(a, "old a"), write(b, "old b"), write(png, "old figure");
  {
    OutputSet set;
    set.write(a, "new a");
    CHECK(read(a) == "old a");  // nothing in place before commit
    CHECK(read(set.staged(a)) == "new a");
    // An error before commit (a failed write, a second file at one path) leaves the old set and no temporary.
    CHECK_THROWS_WITH(set.write((d / "." / "a.csv").string(), "again"), Catch::Contains("named twice as an output"));
  }
  CHECK(read(a) == "old a");
  CHECK(std::distance(fs::directory_iterator(d), fs::directory_iterator()) == 3);
  {
    OutputSet set;
    set.write(a, "new a");
    set.write(b, "new b");
    set.external(png);  // its program makes nothing: the old figure goes, not left beside the new data
    set.commit();
  }
  CHECK(read(a) == "new a");
  CHECK(read(b) == "new b");
  CHECK_FALSE(fs::exists(png));
  fs::remove_all(d);
}

TEST_CASE("an output that is a symbolic link is written through to its target", "[io]") {
  const fs::path d = scratch("output_link");
  write(d / "target.csv", "old");
  fs::create_symlink("target.csv", d / "link.csv");
  write_file_atomically((d / "link.csv").string(), "new");
  CHECK(fs::is_symlink(d / "link.csv"));
  CHECK(read(d / "target.csv") == "new");
  fs::remove_all(d);
}

TEST_CASE("SIGTERM removes the temporaries being written, ends the children, exits with 128 + 15", "[io]") {
  const fs::path d = scratch("interrupt");
  const std::string out = (d / "big.h5").string();
  int pipe_fd[2];
  REQUIRE(::pipe(pipe_fd) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    install_interrupt_handlers();
    const pid_t grandchild = ::fork();
    if (grandchild == 0) {  // holds the pipe's write end open until it is killed
      ::close(pipe_fd[0]);
      for (;;) ::pause();
    }
    ::close(pipe_fd[1]);
    const InterruptForward forward(grandchild);
    AtomicFile file(out);
    write(file.temp_path(), "half of a file");
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  ::close(pipe_fd[1]);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  CHECK(std::distance(fs::directory_iterator(d), fs::directory_iterator()) == 0);
  // The grandchild's end of the pipe closes when it dies: end of file within 5 s.
  pollfd p{pipe_fd[0], POLLIN, 0};
  REQUIRE(::poll(&p, 1, 5000) == 1);
  char c;
  CHECK(::read(pipe_fd[0], &c, 1) == 0);
  ::close(pipe_fd[0]);
  fs::remove_all(d);
}
