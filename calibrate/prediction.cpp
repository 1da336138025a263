#include "calibrate/prediction.hpp"

#include "calibrate/measured_curve.hpp"
#include "calibrate/modulus.hpp"

#include <cmath>

namespace aerobpm {

ModelSpec model_at_density(const ModelSpec& calibrated, const PowerLaw& law, double rho, double rho_ref,
                           double yield_stress_exponent) {
  // rho == rho_ref gives a ratio of exactly 1, so the calibrated model is reproduced bit for bit.
  if (rho == rho_ref) return calibrated;
  const double ratio = law.ratio(rho, rho_ref);
  ModelSpec m = calibrated.scaled(ratio);
  if (auto* law = std::get_if<AerogelStressYieldLaw>(&m.bond_law))
    law->sigma_y *= std::pow(ratio, yield_stress_exponent);
  return m;
}

PredictionItem predict_one(const std::vector<Specimen>& specimens, const ModelSpec& calibrated, const PowerLaw& law,
                           double rho_ref, const PredictionTarget& target, const CompressionSpec& compression,
                           Progress& progress, double yield_stress_exponent) {
  PredictionItem item;
  item.target = target;
  item.modulus_ratio = target.density == rho_ref ? 1.0 : law.ratio(target.density, rho_ref);
  item.model = model_at_density(calibrated, law, target.density, rho_ref, yield_stress_exponent);
  // The punch speed follows the wave speed sqrt(E / rho) (the masses stay): every density is then loaded equally
  // quasi-statically, and with a strain-based yield the run is exactly the calibrated one scaled by the ratio.
  CompressionSpec scaled = compression;
  scaled.punch_speed *= std::sqrt(item.modulus_ratio);
  item.run = run_compression_ensemble(specimens, item.model, scaled, progress);
  item.simulated_modulus = youngs_modulus(item.run.mean);
  for (const auto& r : item.run.runs) item.residual_strain += r.summary.residual_strain / double(item.run.runs.size());
  if (!target.measured_curve.empty()) {
    const MeasuredCurve m = read_measured_curve(target.measured_curve);
    item.cost = curve_distance(m.curve, item.run.mean);
    item.measured_area = curve_area(m.curve);
    item.measured_modulus = youngs_modulus(m.curve);
    item.measured_residual_strain = m.curve.unload.strain.back();
  }
  return item;
}

}  // namespace aerobpm
