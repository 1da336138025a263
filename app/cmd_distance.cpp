// aerobpm distance A.csv B.csv: the paper's Eq. 3 distance between two load/unload curves (A is the reference:
// its largest strain ends the integrals and its area is the scale of the relative distance).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <memory>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "app/commands.hpp"

namespace aerobpm::cli {

void add_distance_command(CLI::App& app) {
  auto files = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "distance",
      "Print the Eq. 3 distance between two curves (CSV: strain, stress_MPa[, stress_std_MPa], branch): the L1 areas "
      "between their loading and their unloading branches from 0 to A's largest strain, in MPa, and relative to "
      "the area under A.");
  cmd->add_option("A", files->first, "reference curve (e.g. the measured one, or the finer run)")->required()->check(CLI::ExistingFile);
  cmd->add_option("B", files->second, "the other curve")->required()->check(CLI::ExistingFile);
  cmd->callback([files] {
    const MeasuredCurve a = read_measured_curve(files->first), b = read_measured_curve(files->second);
    const CostTerms t = curve_distance(a.curve, b.curve);
    const double area = curve_area(a.curve);
    fmt::print("load {:.6g} MPa, unload {:.6g} MPa, total {:.6g} MPa; area under A {:.6g} MPa; relative {:.4f} %\n",
               t.load * 1e-6, t.unload * 1e-6, t.total() * 1e-6, area * 1e-6, 100.0 * t.total() / area);
  });
}

}  // namespace aerobpm::cli
