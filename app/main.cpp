// aerobpm: command-line driver. Each subcommand lives in its own file and registers itself in commands.hpp.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>
#include <new>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "app/log_sinks.hpp"

// Exit codes (README): 0 done; 1 an error in a config, an input file, an output or a run (the message on stderr
// names the file, key or option); CLI11's codes (100 and above) for a malformed command line.
int main(int argc, char** argv) {
  aerobpm::cli::log_to_stdout_and_stderr();
  CLI::App app{"aerobpm " AEROBPM_VERSION
               ": bonded-particle model of biopolymer aerogels - generate specimens, run virtual experiments, "
               "calibrate and predict"};
  app.set_version_flag("--version", std::string(AEROBPM_VERSION));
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
  if (const std::string unknown = aerobpm::cli::unknown_command(app, argc, argv); !unknown.empty()) {
    spdlog::error("{}", unknown);
    return static_cast<int>(CLI::ExitCodes::ExtrasError);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory (a specimen or a run larger than this machine's memory; see its size in the log "
                  "above, and coarse-grain further or use a larger machine)");
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
