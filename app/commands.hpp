#pragma once
// The subcommands of the `aerobpm` driver, one file each (cmd_<name>.cpp).
namespace CLI {
class App;
}

namespace aerobpm::cli {
void add_generate_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_compress_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_predict_command(CLI::App& app);
void add_distance_command(CLI::App& app);
void add_curve_from_texture_command(CLI::App& app);
void add_bend_command(CLI::App& app);
void add_profile_command(CLI::App& app);
void add_study_command(CLI::App& app);
}  // namespace aerobpm::cli
