// Fuzzes the measured-curve CSV reader (parse_measured_curve), with both branches required and with the loading
// branch alone. A curve it accepts must be what the Eq. 3 cost can use: finite values, strictly monotonic
// branches, a finite area and a distance of zero to itself.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace aerobpm;
using aerobpm::fuzz::check;
using aerobpm::fuzz::refused_or_ok;

namespace {
void check_branch(const CurveBranch& b, bool loading) {
  check(b.strain.size() == b.stress.size() && b.strain.size() == b.stress_std.size(), "branch columns differ");
  for (std::size_t k = 0; k < b.size(); ++k) {
    check(std::isfinite(b.strain[k]) && std::isfinite(b.stress[k]) && std::isfinite(b.stress_std[k]),
          "a value is not finite");
    check(b.strain[k] >= 0.0 && b.strain[k] < 1.0, "a strain is outside [0, 1)");
    if (k > 0) check(loading ? b.strain[k] > b.strain[k - 1] : b.strain[k] < b.strain[k - 1], "not monotonic");
  }
}

void check_curve(const Curve& c) {
  check_branch(c.load, true);
  check_branch(c.unload, false);
  // A coarse grid keeps an execution fast; the rules of the cost are the same on every grid.
  constexpr std::size_t grid = 101;
  const CostTerms self = curve_distance(c, c, grid);
  check(self.load == 0.0 && self.unload == 0.0, "a curve's distance to itself is not zero");
  Curve line;
  line.load.push(0.0, 0.0), line.load.push(0.5, 1e6);
  line.unload.push(0.5, 1e6), line.unload.push(0.1, 0.0);
  check(std::isfinite(curve_distance(c, line, grid).total()), "the distance to another curve is not finite");
  check(std::isfinite(curve_area(c, grid)), "the area under the curve is not finite");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (RequiredBranches required : {RequiredBranches::both, RequiredBranches::loading})
    refused_or_ok([&] { check_curve(parse_measured_curve(text, "fuzz.csv", required).curve); });
  return 0;
}
