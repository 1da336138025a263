// Eq. 1 and prediction across densities.
#include <catch2/catch.hpp>

#include <cmath>

#include "calibrate/power_law.hpp"
#include "calibrate/prediction.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
const Specimen& specimen() {
  static const Specimen s =
      generate(load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml"));
  return s;
}

ModelSpec calibrated() {
  ModelSpec m;
  m.bond_youngs = 15e6;
  m.particle_youngs_ratio = 0.3;
  m.bond_law = AerogelLaw{0.0352, -0.3, 30.0};
  return m;
}
}  // namespace

TEST_CASE("Eq. 1: points on the paper's law give a = -11.25 and b = 3.11", "[prediction]") {
  std::vector<double> rho, e;
  for (double r = 30.0; r <= 100.0; r += 5.0) rho.push_back(r), e.push_back(std::exp(-11.25 + 3.11 * std::log(r)));
  const PowerLaw p = fit_power_law(rho, e);
  CHECK(p.a == Approx(-11.25).epsilon(1e-12));
  CHECK(p.b == Approx(3.11).epsilon(1e-12));
  CHECK(p.r2 == Approx(1.0).epsilon(1e-12));
  CHECK(p.se_b < 1e-10);
  CHECK(p.modulus_MPa(66.3) == Approx(std::exp(-11.25 + 3.11 * std::log(66.3))));
  CHECK(p.ratio(46.5, 66.3) == Approx(std::pow(46.5 / 66.3, 3.11)));
}

TEST_CASE("Eq. 1 on the bundled (density, modulus) data: close to the paper's law", "[prediction]") {
  const auto d = read_density_modulus(std::string(AEROBPM_SOURCE_DIR) + "/configs/curves/modulus_vs_density.csv");
  REQUIRE(d.density.size() == 55);
  const PowerLaw p = fit_power_law(d.density, d.modulus_MPa);
  INFO("a = " << p.a << " +- " << p.se_a << ", b = " << p.b << " +- " << p.se_b << ", R^2 = " << p.r2);
  CHECK(std::abs(p.b - 3.11) < 3.0 * p.se_b + 0.3);
  CHECK(p.r2 > 0.8);
  CHECK_THROWS_WITH(parse_density_modulus("rho,E\n1,2\n", "x.csv"), Catch::Contains("x.csv:1"));
  CHECK_THROWS_WITH(parse_density_modulus("density_kg_m3,youngs_modulus_MPa\n50,abc\n", "x.csv"),
                    Catch::Contains("x.csv:2") && Catch::Contains("'abc'"));
}

TEST_CASE("predicting at rho = rho_ref reproduces the calibrated curve exactly", "[prediction]") {
  CompressionSpec spec;
  spec.punch_speed = 4.0;
  const PowerLaw law;
  const Curve calibrated_curve = run_compression(specimen(), calibrated(), spec).curve;
  const PredictionItem same = predict_one({specimen()}, calibrated(), law, 66.3, {"5 g/L", 66.3, ""}, spec);
  CHECK(same.modulus_ratio == 1.0);
  CHECK(same.run.mean.load.stress == calibrated_curve.load.stress);
  CHECK(same.run.mean.unload.stress == calibrated_curve.unload.stress);
}

TEST_CASE("with the strain-based yield the recovered strain is the same for every density", "[prediction]") {
  // The paper's limitation: all moduli scale together, the yield is a strain, so the curve only scales.
  CompressionSpec spec;
  spec.punch_speed = 2.0;
  const PowerLaw law;
  std::vector<double> residual;
  for (double rho : {46.5, 53.0, 66.3}) {
    const PredictionItem p = predict_one({specimen()}, calibrated(), law, 66.3, {"", rho, ""}, spec);
    residual.push_back(p.residual_strain);
  }
  INFO("residual strains " << residual[0] << ", " << residual[1] << ", " << residual[2]);
  const auto [lo, hi] = std::minmax_element(residual.begin(), residual.end());
  CHECK(*hi - *lo <= 0.005);
}

TEST_CASE("stress-based yield in prediction: sigma_y scaled by the modulus ratio to the power m", "[prediction]") {
  ModelSpec m;
  m.bond_youngs = 16e6;
  m.bond_law = AerogelStressYieldLaw{0.64e6, -0.7, 65.0};
  const PowerLaw law;  // the paper's: ratio (46.5 / 66.3)^3.11
  const double r = law.ratio(46.5, 66.3);
  const ModelSpec kept = model_at_density(m, law, 46.5, 66.3);
  CHECK(kept.bond_youngs == Approx(16e6 * r).epsilon(1e-15));
  auto sigma_y = [](const ModelSpec& s) { return std::get<AerogelStressYieldLaw>(s.bond_law).sigma_y; };
  CHECK(sigma_y(kept) == 0.64e6);  // m = 0: the yield stress stays, the yield strain grows as 1/E
  const ModelSpec like_strain = model_at_density(m, law, 46.5, 66.3, 1.0);
  CHECK(sigma_y(like_strain) / like_strain.bond_youngs == Approx(0.64e6 / 16e6).epsilon(1e-14));
  const ModelSpec steeper = model_at_density(m, law, 46.5, 66.3, 1.6);
  CHECK(sigma_y(steeper) / steeper.bond_youngs == Approx(0.04 * std::pow(r, 0.6)).epsilon(1e-14));
  CHECK(std::get<AerogelStressYieldLaw>(steeper.bond_law).beta == -0.7);  // beta and alpha untouched
  m.bond_law = AerogelLaw{0.04, -0.7, 65.0};
  const ModelSpec by_strain = model_at_density(m, law, 46.5, 66.3, 1.6);
  CHECK(std::get<AerogelLaw>(by_strain.bond_law).eps_y == 0.04);  // strain-based: no effect
}

TEST_CASE("quantiles: linear between order statistics", "[prediction]") {
  std::vector<double> v = {4.0, 1.0, 3.0, 2.0, 5.0};
  CHECK(quantile(v, 0.0) == 1.0);
  CHECK(quantile(v, 0.5) == 3.0);
  CHECK(quantile(v, 1.0) == 5.0);
  CHECK(quantile(v, 0.05) == Approx(1.2));
  CHECK(quantile(v, 0.95) == Approx(4.8));
  std::vector<double> one = {7.0};
  CHECK(quantile(one, 0.95) == 7.0);
}

// A band of samples that are all the calibrated law collapses onto the prediction itself, bit for bit; samples
// that differ in eps_y spread it, and the median curve lies inside it.
TEST_CASE("prediction band: samples of one law give the prediction; others spread around it", "[prediction]") {
  CompressionSpec spec;
  spec.punch_speed = 8.0;
  spec.max_strain = 0.1;
  const PowerLaw law;
  const PredictionItem item = predict_one({specimen()}, calibrated(), law, 66.3, {"5 g/L", 66.3, ""}, spec);
  PosteriorSamples same{"samples", {"yield_strain", "softening_ratio"}, {{0.0352, -0.3}, {0.0352, -0.3}, {0.0352, -0.3}}};
  const PredictionBand b = predict_band({specimen()}, item, same, 3, spec, 0.0);
  CHECK(b.lower.load.stress == item.run.mean.load.stress);
  CHECK(b.upper.load.stress == item.run.mean.load.stress);
  CHECK(b.median.unload.stress == item.run.mean.unload.stress);
  CHECK_FALSE(b.median_cost);  // no measured curve

  PosteriorSamples spread{"samples", {"yield_strain"}, {{0.030}, {0.0352}, {0.040}, {0.045}}};
  const PredictionBand s = predict_band({specimen()}, item, spread, 4, spec, 0.0);
  double widest = 0.0;
  for (std::size_t i = 0; i < s.median.load.size(); ++i) {
    CHECK(s.lower.load.stress[i] <= s.median.load.stress[i]);
    CHECK(s.median.load.stress[i] <= s.upper.load.stress[i]);
    widest = std::max(widest, s.upper.load.stress[i] - s.lower.load.stress[i]);
  }
  CHECK(widest > 0.0);
  CHECK_THROWS_WITH(predict_band({specimen()}, item, spread, 5, spec, 0.0),
                    Catch::Contains("4 samples, fewer than the 5 asked for"));
  PosteriorSamples unknown{"samples.csv", {"youngs"}, {{1.0}}};
  CHECK_THROWS_WITH(predict_band({specimen()}, item, unknown, 1, spec, 0.0),
                    Catch::Contains("samples.csv: 'youngs' is not a parameter of bond law 'aerogel'"));
}
