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

TEST_CASE("evaluation log: a columns line without its newline is refused, the file left as it is", "[log]") {
  // Found by tests/fuzz/fuzz_evaluation_log.cpp: the complete part was taken as -1 bytes, and the file resized
  // to that.
  const std::string text = "# aerobpm calibration log; fingerprint abc\nstage,evaluation,x,cost,cost_load,cost_unload,"
                           "wall_seconds";
  CHECK_THROWS_WITH(parse_evaluation_log(text, "log.csv", "abc", {"x"}), Catch::Contains("log.csv: the columns line is cut short"));
  const std::string path = (std::filesystem::temp_directory_path() / "aerobpm_test_torn_columns.csv").string();
  std::ofstream(path) << text;
  CHECK_THROWS_WITH(EvaluationLog(path, "abc", {"x"}), Catch::Contains("cut short"));
  CHECK(std::filesystem::file_size(path) == text.size());
  std::filesystem::remove(path);
}

TEST_CASE("evaluation log: the text reader keeps complete rows and reports where they end", "[log]") {
  const std::string head = "# aerobpm calibration log; fingerprint abc\nstage,evaluation,x,cost,cost_load,cost_unload,"
                           "wall_seconds\n";
  const std::string rows = head + "simplex,1,0.5,3,1,2,0.100\nmodulus,1,0.25,7e6,0,0,1.000\n";
  std::size_t complete = 0;
  const auto entries = parse_evaluation_log(rows + "simplex,2,0.", "log.csv", "abc", {"x"}, &complete);
  REQUIRE(entries.size() == 2);
  CHECK(entries[1].stage == "modulus");
  CHECK(entries[1].cost == 7e6);
  CHECK(complete == rows.size());  // the torn last line is not part of it
  CHECK_THROWS_WITH(parse_evaluation_log(head + "simplex,1,0.5,4,1,2,0.1\n", "log.csv", "abc", {"x"}),
                    Catch::Contains("log.csv:3") && Catch::Contains("was edited"));
}
