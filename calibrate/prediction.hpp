#pragma once
// Prediction across crosslinking degrees (docs/model.md section 6): from a model calibrated at density rho_ref, the
// bond and particle moduli are scaled by E(rho)/E(rho_ref) of the Eq. 1 power law; the bond law parameters stay as
// calibrated (eps_y, beta, alpha; or sigma_y, beta, alpha for the stress-based yield). Each target runs the
// compression (its punch speed scaled by sqrt(E(rho)/E(rho_ref)), so that every density is equally quasi-static)
// and, when its measured curve is given, reports the Eq. 3 distance to it.
#include <optional>
#include <string>
#include <vector>

#include "calibrate/cost.hpp"
#include "calibrate/power_law.hpp"
#include "experiments/compression.hpp"

namespace aerobpm {

struct PredictionTarget {
  std::string name;            // e.g. "0.5 g/L"
  double density = 0.0;        // kg/m^3
  std::string measured_curve;  // optional
};

struct PredictionItem {
  PredictionTarget target;
  double modulus_ratio = 1.0;  // E(rho) / E(rho_ref)
  ModelSpec model;
  EnsembleRun run;
  double simulated_modulus = 0.0, measured_modulus = 0.0;  // Pa (measured: 0 without a curve)
  double residual_strain = 0.0;                            // mean over the specimens
  double measured_residual_strain = 0.0;                   // where the measured unloading ends (with a curve)
  std::optional<CostTerms> cost;
  double measured_area = 0.0;
};

// The model for density rho: moduli scaled by r = law.ratio(rho, rho_ref), everything else unchanged; with the
// stress-based yield, sigma_y is scaled by r^yield_stress_exponent (0: kept; 1: the strain-based law's scaling).
ModelSpec model_at_density(const ModelSpec& calibrated, const PowerLaw& law, double rho, double rho_ref,
                           double yield_stress_exponent = 0.0);

PredictionItem predict_one(const std::vector<Specimen>& specimens, const ModelSpec& calibrated, const PowerLaw& law,
                           double rho_ref, const PredictionTarget& target, const CompressionSpec& compression,
                           Progress& progress = Progress::silent(), double yield_stress_exponent = 0.0);

}  // namespace aerobpm
