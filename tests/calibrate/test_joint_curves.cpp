// Joint calibration (calibrate/joint_curves.hpp): bending curves read as measured curves, the joint cost as the sum
// of each curve's distance scaled by its area, and a joint curve at another density run as `predict` runs it.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "calibrate/calibration_job.hpp"
#include "calibrate/joint_curves.hpp"
#include "calibrate/objective.hpp"
#include "calibrate/prediction.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
std::string preset(const std::string& name) {
  return std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/" + name + ".toml";
}

// The full-scale preset coarse-grained to about this many particles.
Specimen small(const std::string& full_preset, double particles) {
  return generate(coarse_grain(load_generator_spec(preset(full_preset)), particles));
}
}  // namespace

TEST_CASE("joint curves: a bending curve reads in mm and N; its header says what it holds", "[joint]") {
  const MeasuredCurve b = parse_measured_curve(
      "# density_kg_m3 = 66.3\ndisplacement_mm,force_N,force_std_N,branch\n0,0,0,load\n0.5,2.0,0.1,load\n"
      "1.0,3.0,0.2,load\n",
      "b.csv", RequiredBranches::loading);
  CHECK(b.quantity == CurveQuantity::force_displacement);
  CHECK(b.curve.load.strain[1] == Approx(5e-4));
  CHECK(b.curve.load.stress[2] == 3.0);
  CHECK(b.curve.load.stress_std[2] == 0.2);
  CHECK(*b.number("density_kg_m3") == 66.3);
  CHECK(parse_measured_curve("strain,stress_MPa,branch\n0,0,load\n0.1,1.0,load\n", "c.csv", RequiredBranches::loading)
            .quantity == CurveQuantity::stress_strain);
  // A displacement is no strain: beyond 1 mm it is still a displacement; a force column with a stress's spread is not.
  CHECK_NOTHROW(parse_measured_curve("displacement_mm,force_N,branch\n0,0,load\n3,1,load\n", "d.csv",
                                     RequiredBranches::loading));
  CHECK_THROWS_WITH(parse_measured_curve("displacement_mm,force_N,stress_std_MPa,branch\n0,0,0,load\n", "e.csv",
                                         RequiredBranches::loading),
                    Catch::Contains("e.csv:1") && Catch::Contains("displacement_mm,force_N[,force_std_N],branch"));
  CHECK_THROWS_WITH(parse_measured_curve("displacement_mm,force_N,branch\n0,0,load\n1,2e7,load\n", "f.csv",
                                         RequiredBranches::loading),
                    Catch::Contains("f.csv:3") && Catch::Contains("N"));
}

TEST_CASE("joint curves: the cost is the measured curve's distance plus each curve's, scaled by its area", "[joint]") {
  CalibrationProblem p;
  p.specimens.push_back(generate(load_generator_spec(preset("cg_300"))));
  p.model.bond_youngs = 20e6;
  p.model.bond_law = AerogelLaw{0.0352, -0.3, 30.0};
  p.compression.punch_speed = 4.0, p.compression.slow_strain = 0.0, p.compression.max_strain = 0.1;
  p.measured.path = "synthetic";
  p.measured.curve = run_compression(p.specimens[0], p.model, p.compression).curve;

  // A compression curve at half the modulus (run as `predict` runs a density: moduli x r, speed x sqrt(r)) and a
  // bending of a 500-particle beam to 4 mm, both made at the truth.
  JointCurve half;
  half.name = "half";
  half.modulus_ratio = 0.5;
  half.compression = p.compression;
  half.compression.punch_speed *= std::sqrt(0.5);
  half.measured.curve = run_compression(p.specimens[0], p.model.scaled(0.5), half.compression).curve;
  JointCurve bend;
  bend.experiment = CurveExperiment::bending;
  bend.name = "bend";
  bend.bending.max_displacement = 4e-3, bend.bending.punch_speed = 2.0;  // far enough to yield bonds
  bend.specimens.push_back(small("bending_full", 500));
  bend.measured.quantity = CurveQuantity::force_displacement;
  bend.measured.curve = run_bending(bend.specimens[0], p.model, bend.bending).curve;
  for (JointCurve* j : {&half, &bend}) {
    j->weight = j == &half ? 1.0 : 2.0;
    j->scale = j->weight * curve_area(p.measured.curve) / curve_area(j->measured.curve);
    p.joint.push_back(*j);
  }

  // The joint curve at half the modulus is the one predict makes at that density's ratio.
  const ModelSpec m = p.model;
  const Curve run_half = simulate_joint_curve(p.joint[0], {m}, p.specimens, Ranks::single()).front();
  CHECK(run_half.load.stress == half.measured.curve.load.stress);

  CalibrationSpec spec;
  spec.fit_modulus = false;
  const std::string log_path =
      (std::filesystem::temp_directory_path() / ("aerobpm_joint_" + std::to_string(::getpid()) + ".csv")).string();
  std::filesystem::remove(log_path);
  EvaluationLog log(log_path, "joint", log_columns(p.model.bond_law));
  Objective obj(p, spec, log, Ranks::single(), p.model);
  // At the truth every curve is reproduced bit for bit: the cost is zero.
  CHECK(obj({0.0352, -0.3, 30.0}) == 0.0);
  // Elsewhere: the measured curve's distance plus each curve's, times its scale, branch by branch.
  const std::vector<double> x = {0.04, -0.5, 20.0};
  const double cost = obj(x);
  ModelSpec at = p.model;
  at.bond_law = AerogelLaw{x[0], x[1], x[2]};
  const CostTerms main = curve_distance(p.measured.curve, run_compression(p.specimens[0], at, p.compression).curve);
  const CostTerms h = curve_distance(half.measured.curve, simulate_joint_curve(p.joint[0], {at}, p.specimens, Ranks::single()).front());
  const CostTerms b = curve_distance(bend.measured.curve, simulate_joint_curve(p.joint[1], {at}, p.specimens, Ranks::single()).front());
  CHECK(h.total() > 0.0);
  CHECK(b.total() > 0.0);
  CHECK(cost == Approx(main.total() + p.joint[0].scale * h.total() + p.joint[1].scale * b.total()).epsilon(1e-12));
  CHECK(log.entries().back().cost_load ==
        Approx(main.load + p.joint[0].scale * h.load + p.joint[1].scale * b.load).epsilon(1e-12));
  // The log answers a repeated point without a run.
  CHECK(obj.cost_at(x, "simplex", 3).logged_as == "simplex");
  std::filesystem::remove(log_path);
}

TEST_CASE("joint curves: the shipped joint config has each curve at its density, moduli and punch speed by Eq. 1",
          "[joint]") {
  const std::string src = AEROBPM_SOURCE_DIR;
  const CalibrationJob job = read_calibration_job(src + "/configs/calibration/alginate_joint_cg1k.toml");
  REQUIRE(job.joint.curves.size() == 2);
  CHECK(job.joint.reference_density == 66.3);
  const PowerLaw& law = job.joint.power_law.law;
  CHECK(law.points > 10);
  const double area = curve_area(job.measured.curve);
  for (const auto& [k, rho] : {std::pair{0, 53.0}, std::pair{1, 46.5}}) {
    const JointCurve& c = job.joint.curves[std::size_t(k)];
    CHECK(c.experiment == CurveExperiment::compression);
    CHECK(c.density == rho);
    CHECK(c.modulus_ratio == Approx(std::pow(rho / 66.3, law.b)).epsilon(1e-12));
    CHECK(c.modulus_ratio < 1.0);
    CHECK(c.compression.punch_speed == Approx(job.compression.punch_speed * std::sqrt(c.modulus_ratio)));
    CHECK(c.scale == Approx(area / curve_area(c.measured.curve)));
  }
  // The log's fingerprint covers the curves' and the Eq. 1 data's bytes.
  std::size_t hashed = 0;
  for (const LogInput& in : job.inputs) hashed += in.role == "joint_curve" || in.role == "power_law_data";
  CHECK(hashed == 3);
}
