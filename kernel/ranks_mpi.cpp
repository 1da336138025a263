// The transport of kernel/ranks.hpp over MPI (built with AEROBPM_MPI).
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "kernel/ranks_transport.hpp"

namespace aerobpm::transport {

namespace {
// A communicator of its own for the failure barrier (all_arrive): a barrier on the world communicator could
// match a collective that another rank is still inside.
MPI_Comm failure_comm = MPI_COMM_NULL;

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(fmt::format("MPI {} failed: {}", what, std::string(text, std::size_t(length))));
}

int as_count(std::size_t n) {
  // MPI counts are ints: one rank's results of one call must stay below 2 GiB.
  if (n > std::size_t(std::numeric_limits<int>::max()))
    throw std::runtime_error(fmt::format("{} bytes to send between ranks at once: more than MPI's 2 GiB per call "
                                         "(fewer specimens per evaluation, or smaller ones)", n));
  return int(n);
}
}  // namespace

bool available() { return true; }

void start(int& argc, char**& argv, int& rank, int& size) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "initialisation");
  // Errors come back as codes (check() turns them into exceptions with MPI's text) instead of aborting at once.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank), "Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size), "Comm_size");
  check(MPI_Comm_dup(MPI_COMM_WORLD, &failure_comm), "Comm_dup");
}

void stop() {
  if (failure_comm != MPI_COMM_NULL) MPI_Comm_free(&failure_comm);
  MPI_Finalize();
}

std::vector<std::string> all_gather(const std::string& mine) {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int count = as_count(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "Allgather");
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) offsets[r] = as_count(total), total += std::size_t(counts[r]);
  as_count(total);
  std::string all(total, '\0');
  check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE,
                       MPI_COMM_WORLD),
        "Allgatherv");
  std::vector<std::string> out;
  for (int r = 0; r < size; ++r)
    out.push_back(all.substr(std::size_t(offsets[std::size_t(r)]), std::size_t(counts[std::size_t(r)])));
  return out;
}

std::string broadcast(const std::string& from_root) {
  std::uint64_t n = from_root.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "Bcast");
  std::string bytes = from_root;
  bytes.resize(std::size_t(n));
  check(MPI_Bcast(bytes.data(), as_count(std::size_t(n)), MPI_BYTE, 0, MPI_COMM_WORLD), "Bcast");
  return bytes;
}

bool all_arrive(double grace_seconds) {
  MPI_Request request;
  if (MPI_Ibarrier(failure_comm, &request) != MPI_SUCCESS) return false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_seconds);
  for (;;) {
    int done = 0;
    if (MPI_Test(&request, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) return false;
    if (done) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void abort_job(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; should it, this rank still ends
}

}  // namespace aerobpm::transport
