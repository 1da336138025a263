#pragma once
// Measured curves from a texture analyser's exports (TA.XT, Instron, Zwick; docs/calibration.md "Curves from a
// texture analyser"): one file per replicate sample of one material, each a uniaxial compression loaded to some
// strain and unloaded, turned into the curve CSV read_measured_curve reads (measured_curve.hpp): the mean and the
// sample standard deviation of the stress over the replicates on one strain grid.
//
// A file: any preamble lines, then a header naming the columns, separated by commas, semicolons or tabs (the
// header's separator is the file's; quotes around a field are dropped; with ';' or a tab a decimal comma reads as
// a point). The force and the travel columns are found by name, any case: force, load, standard force,
// compressive load/force (kraft, standardkraft); travel, distance, displacement, extension, compressive
// extension, deformation, standard travel (weg, standardweg); or the names given in the options. A name may carry
// its unit, "Force (N)", "Distance [mm]", "force_N", "Kraft / N", or a line of units may follow the header,
// "(s),(mm),(N)"; without one the force is in N and the travel in mm. Other columns (time, the instrument's own
// stress and strain) are ignored.
//
// A replicate: stress = F / (pi d^2 / 4); strain = (travel - travel at contact) / height, contact being the first
// row whose force is at least the trigger force (rows before it, the approach, are dropped). The row of the
// largest travel, the turning point, ends the loading branch and starts the unloading branch; within a branch a
// row whose travel does not pass every earlier one of the branch (a pause, the crosshead's jitter) is skipped.
// The replicates: each branch interpolated linearly onto one grid, the loading branch 0, h, 2h, ... up to the
// largest strain every replicate reaches, the unloading branch from there down to the smallest strain every one
// returns to (not below 0); mean and sample standard deviation (n - 1) per grid point.
//
// Errors name the file and the line (and the column): a file that cannot be read, no header naming a force and a
// travel column (the accepted names listed), a unit that is not one of force or length, a field that is not a
// number or not finite, a force below -negative_force_tolerance x the largest force, a force that never reaches
// the trigger, a travel that never increases after contact or never turns (no unloading, unless loading_only), a
// strain of 1 or more, fewer than 2 data rows; two inputs that are the same file or have the same bytes.
#include <string>
#include <vector>

#include "experiments/curve.hpp"
#include "kernel/params.hpp"

namespace aerobpm {

struct TextureOptions {
  double diameter = 0.0;                    // m, the samples' diameter (required)
  double height = 0.0;                      // m, their height before the test (required)
  double strain_spacing = 0.002;            // of the output's grid
  double trigger_force = 0.0;               // N: contact is the first row whose force reaches it
  double negative_force_tolerance = 0.01;   // a force below -this x the replicate's largest force is refused
  double density = 0.0;                     // kg/m^3, written as the curve's density_kg_m3 (0: not written)
  std::string force_column, travel_column;  // the header's names of the columns (empty: found by name)
  bool loading_only = false;                // a curve of the loading branch alone (tests without unloading)
};
// The declared ranges of the numeric options (checked by option_value, named by the command line's options).
Fields<TextureOptions> texture_option_params();

// One export as read: per data row the force (N), the travel (m) and the line.
struct TextureExport {
  std::string path, sha256;                 // the SHA-256 of the bytes read
  std::string force_column, travel_column;  // as the header names them
  std::size_t header_line = 0;
  std::vector<double> force, travel;
  std::vector<std::size_t> line;
};
// Throws InputFileError "file:line: what".
TextureExport parse_texture_export(const std::string& text, const std::string& source, const TextureOptions& options);
TextureExport read_texture_export(const std::string& path, const TextureOptions& options);

// One replicate as stress (Pa) against strain, its branches in the order of travel (stress_std 0).
struct Replicate {
  std::string path;
  Curve curve;
  std::size_t contact_line = 0, turn_line = 0;  // the rows of the travel's zero and of its largest value
};
Replicate replicate_curve(const TextureExport& data, const TextureOptions& options);

struct TextureCurve {
  Curve curve;                        // mean and sample standard deviation over the replicates
  std::vector<std::string> warnings;  // replicates that reach different strains, a single replicate
};
// The replicates on one grid, averaged (the rules above); throws std::invalid_argument when they share no range.
TextureCurve average_replicates(const std::vector<Replicate>& replicates, const TextureOptions& options);

// The curve CSV: the metadata ("# key = value": samples, diameter_mm, height_mm, strain_spacing,
// trigger_force_N, density_kg_m3 when given, each source's path, SHA-256, columns and lines), then the rows.
std::string texture_curve_csv(const TextureCurve& curve, const std::vector<TextureExport>& sources,
                              const TextureOptions& options);

struct TextureCurveResult {
  TextureCurve curve;
  std::vector<Replicate> replicates;
};
// The whole conversion: the inputs checked (distinct files and contents; the output's folder writable and the
// output none of them), each read, split and averaged, the CSV checked by read_measured_curve's parser and written
// atomically (io/atomic_file.hpp: a failure leaves the previous file, or none).
TextureCurveResult curve_from_texture(const std::vector<std::string>& files, const std::string& output,
                                      const TextureOptions& options);

}  // namespace aerobpm
