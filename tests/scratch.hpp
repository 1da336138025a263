#pragma once
// Scratch files for tests: a fresh folder per test and process (tests of several builds may run at once), and
// whole-file reads and writes.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace aerobpm::testing {

inline std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / fmt::format("aerobpm_test_{}_{}", name, ::getpid());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
inline void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }
inline std::string read(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace aerobpm::testing
