// aerobpm: command-line driver. Each subcommand lives in its own file (app/cmd_*.cpp); commands.hpp lists them.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>
#include <new>
#include <optional>
#include <set>
#include <string>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "app/log_sinks.hpp"
#include "io/interrupt.hpp"
#include "kernel/ranks.hpp"

namespace {
// The commands that spread their work over MPI ranks (docs/cluster.md); under mpirun the others run on rank 0
// alone while the other ranks end at once.
bool spreads_work(const std::string& command) {
  static const std::set<std::string> spreading = {"compress", "bend", "calibrate", "predict", "profile", "study"};
  return spreading.count(command) > 0;
}
}  // namespace

// Exit codes (README): 0 done; 1 an error in a config, an input file, an output or a run (the message on stderr
// names the file, key or option); CLI11's codes (100 and above) for a malformed command line.
int main(int argc, char** argv) {
  aerobpm::cli::log_to_stdout_and_stderr();
  std::optional<aerobpm::RanksSession> session;
  try {
    session.emplace(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  aerobpm::install_interrupt_handlers();  // SIGINT / SIGTERM: temporaries removed, children ended, 128 + signal
  const aerobpm::Ranks& ranks = aerobpm::Ranks::world();
  // The root alone talks; the others compute. A rank's error that the others do not share is still printed
  // (RanksSession::report_error).
  if (!ranks.root()) spdlog::set_level(spdlog::level::off);
  if (!ranks.root() && !(argc > 1 && spreads_work(argv[1]))) return 0;
  CLI::App app{"aerobpm " AEROBPM_VERSION
               ": bonded-particle model of biopolymer aerogels - generate specimens, run virtual experiments, "
               "calibrate and predict"};
  app.require_subcommand(1);
  aerobpm::cli::add_generate_command(app);
  aerobpm::cli::add_import_command(app);
  aerobpm::cli::add_export_command(app);
  aerobpm::cli::add_compress_command(app);
  aerobpm::cli::add_bend_command(app);
  aerobpm::cli::add_calibrate_command(app);
  aerobpm::cli::add_predict_command(app);
  aerobpm::cli::add_profile_command(app);
  aerobpm::cli::add_study_command(app);
  aerobpm::cli::add_distance_command(app);
  aerobpm::cli::add_curve_from_texture_command(app);
  aerobpm::cli::add_version_flags(app, std::string(AEROBPM_VERSION) +
                                           (aerobpm::built_with_mpi() ? " (with MPI)" : " (without MPI)"));
  if (const std::string unknown = aerobpm::cli::unknown_command(app, argc, argv); !unknown.empty()) {
    spdlog::error("{}", unknown);
    return static_cast<int>(CLI::ExitCodes::ExtrasError);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ranks.root() ? app.exit(e) : e.get_exit_code();
  } catch (const std::bad_alloc&) {
    const char* message = "out of memory (a specimen or a run larger than this machine's memory; see its size in the "
                          "log above, and coarse-grain further or use a larger machine)";
    if (session->report_error(message)) spdlog::error("{}", message);
    return 1;
  } catch (const std::exception& e) {
    const std::string message = aerobpm::cli::printable(e.what());
    if (session->report_error(message)) spdlog::error("{}", message);
    return 1;
  }
  return 0;
}
