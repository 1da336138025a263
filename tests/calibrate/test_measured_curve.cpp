// Measured curves: the bundled files parse; bad files are refused naming the file and the line.
#include <catch2/catch.hpp>

#include "calibrate/measured_curve.hpp"

using namespace aerobpm;

namespace {
const char* kGood =
    "# a comment\n# density_kg_m3 = 66.3\nstrain,stress_MPa,stress_std_MPa,branch\n"
    "0.0,0.0,0.0,load\n0.1,1.0,0.1,load\n0.2,1.5,0.1,load\n0.2,1.5,0.1,unload\n0.15,0.0,0.0,unload\n";

std::string with_line(const std::string& line, int where) {
  std::string s = kGood;
  std::size_t pos = 0;
  for (int k = 0; k < where; ++k) pos = s.find('\n', pos) + 1;
  return s.insert(pos, line + "\n");
}
}  // namespace

TEST_CASE("the bundled reference curves parse with their metadata", "[curves]") {
  for (const char* name : {"alginate_0p5gL.csv", "alginate_1gL.csv", "alginate_5gL.csv"}) {
    const MeasuredCurve m = read_measured_curve(std::string(AEROBPM_SOURCE_DIR) + "/configs/curves/" + name);
    CHECK(m.curve.load.size() > 100);
    CHECK(m.curve.unload.size() > 10);
    CHECK(m.curve.load.strain.back() == Approx(0.4));
    REQUIRE(m.number("density_kg_m3"));
    CHECK(*m.number("youngs_modulus_MPa") > 0.0);
  }
}

TEST_CASE("a good file: SI stresses, branches in order of travel", "[curves]") {
  const MeasuredCurve m = parse_measured_curve(kGood, "good.csv");
  CHECK(m.curve.load.stress[1] == 1e6);
  CHECK(m.curve.unload.strain.front() == 0.2);
  CHECK(*m.number("density_kg_m3") == 66.3);
}

TEST_CASE("bad curve files are refused with file and line", "[curves]") {
  using Catch::Contains;
  CHECK_THROWS_WITH(parse_measured_curve(with_line("0.05,0.5,0.1,load", 6), "f.csv"),
                    Contains("f.csv:7") && Contains("strictly increasing"));
  CHECK_THROWS_WITH(parse_measured_curve(with_line("0.3,0.5,0.1,unload", 8), "f.csv"),
                    Contains("f.csv:9") && Contains("strictly decreasing"));
  CHECK_THROWS_WITH(parse_measured_curve(with_line("0.3,abc,0.1,load", 6), "f.csv"),
                    Contains("f.csv:7") && Contains("stress_MPa 'abc' is not a number"));
  CHECK_THROWS_WITH(parse_measured_curve(with_line("0.3,nan,0.1,load", 6), "f.csv"), Contains("not finite"));
  CHECK_THROWS_WITH(parse_measured_curve(with_line("-0.1,0.5,0.1,load", 3), "f.csv"),
                    Contains("f.csv:4") && Contains("negative strain"));
  CHECK_THROWS_WITH(parse_measured_curve(with_line("0.3,0.5,0.1,reload", 6), "f.csv"),
                    Contains("branch 'reload'"));
  CHECK_THROWS_WITH(parse_measured_curve("strain,stress_MPa,branch\n0,0,load\n0.1,1,load\n", "f.csv"),
                    Contains("unloading branch") && Contains("missing"));
  CHECK_THROWS_WITH(parse_measured_curve("e,s\n0,0\n", "f.csv"), Contains("f.csv:1") && Contains("header"));
  CHECK_THROWS_WITH(read_measured_curve("/nonexistent.csv"), Contains("cannot open"));
}

TEST_CASE("a loading-only curve is read when only the loading branch is required", "[curves]") {
  using Catch::Contains;
  const char* loading_only = "strain,stress_MPa,branch\n0,0,load\n0.1,1,load\n0.2,1.5,load\n";
  const MeasuredCurve m = parse_measured_curve(loading_only, "run.csv", RequiredBranches::loading);
  CHECK(m.curve.load.size() == 3);
  CHECK(m.curve.unload.empty());
  CHECK(m.curve.load.stress.back() == 1.5e6);
  // The loading branch stays required.
  CHECK_THROWS_WITH(parse_measured_curve("strain,stress_MPa,branch\n0,0,unload\n", "run.csv", RequiredBranches::loading),
                    Contains("loading branch") && Contains("missing"));
}
