#pragma once
// Measured load/unload curves from CSV, in the format of the bundled reference curves (configs/curves/):
//   # comment lines; "# key = value" lines are kept as metadata (e.g. density_kg_m3, youngs_modulus_MPa)
//   strain,stress_MPa[,stress_std_MPa],branch
//   0.000,0.0000,0.0000,load
// or, for a three-point bending test (the bending.csv that `aerobpm bend` writes has this form):
//   displacement_mm,force_N[,force_std_N],branch
// Strain (displacement) must be >= 0, increase along the loading branch and decrease along the unloading branch; both branches
// must be present (the loading branch alone for curves of loading-only runs); every value finite. Errors name
// the file and the line.
#include <map>
#include <optional>
#include <string>

#include "experiments/curve.hpp"

namespace aerobpm {

// What a curve holds: stress (Pa) against strain, or force (N) against displacement (m).
enum class CurveQuantity { stress_strain, force_displacement };

struct MeasuredCurve {
  std::string path;
  CurveQuantity quantity = CurveQuantity::stress_strain;
  Curve curve;                                // SI (stress in Pa; or force in N against displacement in m)
  std::map<std::string, std::string> metadata;  // from "# key = value" comment lines
  std::optional<double> number(const std::string& key) const;
};

// The branches a curve file must have: both (measured curves, calibration targets), or the loading branch alone
// (the curve of a loading-only run).
enum class RequiredBranches { both, loading };

MeasuredCurve read_measured_curve(const std::string& path, RequiredBranches required = RequiredBranches::both);
MeasuredCurve parse_measured_curve(const std::string& text, const std::string& source_name,
                                   RequiredBranches required = RequiredBranches::both);

}  // namespace aerobpm
