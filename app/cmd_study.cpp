// aerobpm study CONFIG: the fidelity study, what accuracy costs in time (calibrate/fidelity_study.hpp,
// docs/fidelity.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>

#include "app/commands.hpp"
#include "calibrate/fidelity_study.hpp"

namespace aerobpm::cli {

void add_study_command(CLI::App& app) {
  struct Options {
    std::string config, output;
    bool report_only = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "The fidelity study: runs the compression of the [study] base config over particle counts (coarse "
      "graining), punch speeds, time-step safety factors and numbers of averaged specimens (one factor at a time "
      "around a baseline, plus [[study.extra]] settings), each as a child process; records wall time, peak "
      "memory and the Eq. 3 distance to the highest-fidelity reference curve (relative to its area). Resumes from "
      "study.csv. Writes study.csv, study.md and pareto.png (error against wall time with the Pareto front).");
  cmd->add_option("CONFIG", opt->config, "study config (TOML), e.g. configs/study/reduced.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [study] directory)");
  cmd->add_flag("--report", opt->report_only,
                "run nothing: write the table and plot of the settings finished so far (e.g. of a study still running)");
  cmd->footer("Config tables and keys (units in the names):\n\n" + describe_study_keys());
  cmd->callback([opt] {
    // The children are this very executable, so that a study never mixes builds.
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    run_study(read_study_config(opt->config, opt->output), self, opt->report_only, Ranks::world());
  });
}

}  // namespace aerobpm::cli
