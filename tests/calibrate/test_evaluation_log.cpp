// The calibration log: exact round trip of parameters, replay, refusal of a foreign log, torn last line.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "calibrate/evaluation_log.hpp"

using namespace aerobpm;

TEST_CASE("evaluation log: append, reopen, find exactly, refuse another calibration's log", "[log]") {
  const std::string path = (std::filesystem::temp_directory_path() / "aerobpm_test_log.csv").string();
  std::filesystem::remove(path);
  const std::vector<std::string> names = {"yield_strain", "softening_ratio", "interlocking_ratio"};
  const std::vector<double> x = {0.035200000000000002, -0.31415926535897931, 30.000000000000004};
  {
    EvaluationLog log(path, "abc", names);
    log.append({"simplex", 1, x, 1.25e5, 1e5, 2.5e4, 3.0});
  }
  {
    std::ofstream torn(path, std::ios::app);
    torn << "simplex,2,0.03";  // a line cut short by a kill
  }
  EvaluationLog log(path, "abc", names);
  REQUIRE(log.entries().size() == 1);
  const auto found = log.find("simplex", x);
  REQUIRE(found);
  CHECK(found->cost == 1.25e5);
  CHECK(found->params == x);  // bitwise
  CHECK_FALSE(log.find("simplex", {0.0352, -0.3, 30.0}));
  CHECK_FALSE(log.find("modulus", x));
  CHECK_THROWS_WITH(EvaluationLog(path, "other", names), Catch::Contains("different calibration"));
  // The torn line was cut off, so the next evaluation lands on a line of its own.
  log.append({"simplex", 2, {0.04, -0.3, 30.0}, 2e5, 1e5, 1e5, 2.0});
  EvaluationLog again(path, "abc", names);
  CHECK(again.entries().size() == 2);
  CHECK(again.find("simplex", {0.04, -0.3, 30.0})->cost == 2e5);
  std::filesystem::remove(path);
}
