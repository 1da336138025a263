#pragma once
// The curves a calibration fits together with its measured curve, one bond law for all (docs/calibration.md,
// "Joint calibration"):
//   [calibration.power_law]              Eq. 1 (data = CSV, or a and b): the moduli of a curve at another density
//   [[calibration.curve]]                one table per curve
//   experiment = "compression"           or "bending"
//   measured_curve = "../curves/alginate_1gL.csv"    its density from the header (default: the measured curve's)
//   weight = 1.0
//   [calibration.curve.specimen]         bending: its specimens, as an experiment's [specimen]
//   [calibration.curve.bending]          bending: its protocol, as `aerobpm bend`'s [bending]
// A curve at density rho has the calibration's model with both moduli scaled by r = E(rho) / E(rho_ref) (rho_ref
// the measured curve's density), as `predict` scales them. A compression curve runs the calibration's specimens and
// [compression] with the punch speed scaled by sqrt(r), so that every density is loaded equally quasi-statically; a
// bending curve runs its own specimens and protocol. Each adds weight x its Eq. 3 distance x (the area under the
// measured curve / the area under its own) to the cost: every curve counts by its misfit relative to its own size,
// in the units of the measured curve's cost.
#include <string>
#include <vector>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/power_law_config.hpp"
#include "experiments/bending.hpp"
#include "experiments/compression.hpp"
#include "experiments/specimen_source.hpp"
#include "io/config.hpp"

namespace aerobpm {

enum class CurveExperiment { compression, bending };

struct JointCurve {
  CurveExperiment experiment = CurveExperiment::compression;
  std::string name;  // the measured curve's file stem: its outputs' names
  MeasuredCurve measured;
  double weight = 1.0;
  double density = 0.0;        // kg/m^3
  double modulus_ratio = 1.0;  // E(density) / E(rho_ref)
  double scale = 1.0;          // weight x the measured curve's area / this curve's area
  CompressionSpec compression;  // compression: the calibration's, its punch speed x sqrt(modulus_ratio)
  BendingSpec bending;          // bending
  SpecimenSource source;        // bending: where its specimens come from ...
  std::vector<Specimen> specimens;  // ... made once before the calibration (make_joint_specimens)
};

struct JointCurves {
  PowerLawConfig power_law;  // the paper's a and b unless [calibration.power_law] is given (needed for other densities)
  double reference_density = 0.0;
  std::vector<JointCurve> curves;
};

// [calibration] power_law and curve tables; `measured` and `compression` are the calibration's.
JointCurves read_joint_curves(const ConfigTable& calibration, const std::string& base_dir, const MeasuredCurve& measured,
                              const CompressionSpec& compression, std::size_t cost_grid);
// The bending curves' specimens, each source generated (or loaded) once, their punch speeds checked.
void make_joint_specimens(JointCurves& joint, const ConfigTable& calibration, const ModelSpec& model);
std::vector<KeyRow> joint_curve_key_rows();

// The model of curve j for the calibration's model m: its moduli scaled to the curve's density.
ModelSpec joint_model(const JointCurve& j, const ModelSpec& m);
// Curve j's mean simulated curve for each of the calibration's models, one batch spread over the ranks;
// calibration_specimens are those of the compression curves.
std::vector<Curve> simulate_joint_curve(const JointCurve& j, const std::vector<ModelSpec>& models,
                                        const std::vector<Specimen>& calibration_specimens, const Ranks& ranks);
// The curves' part of the cost: scale_j x curve_distance(measured_j, simulated[j]), branch by branch.
CostTerms joint_distance(const std::vector<JointCurve>& curves, const std::vector<Curve>& simulated, std::size_t grid);

}  // namespace aerobpm
