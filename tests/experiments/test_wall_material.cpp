// The walls' material keys: a sphere pressed onto the platform and under the punch of a compression scene feels
// the Hertz force of the configured wall material, 4/3 E* sqrt(R) delta^1.5 with 1/E* = (1 - nu1^2)/E1 +
// (1 - nu2^2)/E2; the time-step bound follows it; a config without the keys gives steel, bit for bit as before.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "experiments/bending.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/compression.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/compression_job.hpp"
#include "kernel/simulation.hpp"

using namespace aerobpm;

namespace {
// One sphere of radius 0.5 mm at the origin, as a specimen (vertical cylinder around it).
Specimen one_sphere() {
  Specimen s;
  s.spec.shape = {.diameter = 1e-3, .length = 1e-3, .horizontal = false};
  s.particles.add(Vec3(0, 0, 0.5e-3), 0.5e-3, 147.0, 100e6, 0.2);
  s.stats.particles = 1;
  return s;
}

ModelSpec soft_model() {
  ModelSpec m;
  m.bond_youngs = 20e6;
  m.particle_youngs_ratio = 0.3;  // particles 6 MPa
  m.poisson = 0.2;
  m.effects.damping = false;
  return m;
}

CompressionSpec compression_from(const std::string& toml) {
  return read_compression_spec(ConfigTable::parse("[compression]\n" + toml, "test.toml"));
}

// The force on the sphere once it has been moved by dz (down: into the platform; up: into the punch).
Vec3 force_after_shift(const CompressionSpec& spec, const ModelSpec& model, double dz) {
  double height = 0.0, top = 0.0;
  Scene scene = compression_scene(one_sphere(), model, spec, height, top);
  scene.particles.position[0].z() += dz;
  scene.particles.prescribed = {1};
  Simulation sim(std::move(scene));
  return sim.particles().force[0];
}

double hertz(double e1, double nu1, double e2, double nu2, double radius, double delta) {
  const double e_star = 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
  return 4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(delta, 1.5);
}
}  // namespace

TEST_CASE("platform and punch of a configured material: the Hertz force of their effective modulus",
          "[walls][compression]") {
  const ModelSpec model = soft_model();
  const double r = 0.5e-3, delta = 0.01 * r, e_p = model.particle_youngs(), nu_p = model.poisson;
  const CompressionSpec spec = compression_from(
      "platform_youngs_modulus_GPa = 0.05\nplatform_poisson_ratio = 0.45\n"
      "punch_youngs_modulus_GPa = 3.2\npunch_poisson_ratio = 0.35\n");
  CHECK(spec.support_youngs == 0.05e9);
  CHECK(spec.punch_poisson == 0.35);
  const double on_platform = force_after_shift(spec, model, -delta).z();
  const double under_punch = -force_after_shift(spec, model, +delta).z();
  CHECK(std::abs(on_platform / hertz(e_p, nu_p, 0.05e9, 0.45, r, delta) - 1.0) < 1e-12);
  CHECK(std::abs(under_punch / hertz(e_p, nu_p, 3.2e9, 0.35, r, delta) - 1.0) < 1e-12);

  // The walls of the particles' own material: E* = E / (2 (1 - nu^2)).
  const CompressionSpec own = compression_from("walls_of_particle_material = true\n");
  const double own_force = force_after_shift(own, model, -delta).z();
  CHECK(std::abs(own_force / hertz(e_p, nu_p, e_p, nu_p, r, delta) - 1.0) < 1e-12);
  CHECK(std::abs(own_force / (4.0 / 3.0 * e_p / (2.0 * (1.0 - nu_p * nu_p)) * std::sqrt(r) * std::pow(delta, 1.5)) -
                 1.0) < 1e-12);
  CHECK_THROWS_WITH(compression_from("walls_of_particle_material = true\npunch_poisson_ratio = 0.3\n"),
                    Catch::Contains("punch_poisson_ratio") && Catch::Contains("not both"));
  CHECK_THROWS_WITH(compression_from("platform_poisson_ratio = 0.6\n"),
                    Catch::Contains("platform_poisson_ratio") && Catch::Contains("0.5"));
  CHECK_THROWS_WITH(compression_from("punch_youngs_modulus_GPa = 0\n"), Catch::Contains("punch_youngs_modulus_GPa"));
}

TEST_CASE("without the wall keys the walls are steel, bit for bit the force of a default Wall", "[walls][compression]") {
  const ModelSpec model = soft_model();
  const double r = 0.5e-3, delta = 0.01 * r;
  const CompressionSpec spec = compression_from("max_strain = 0.05\n");
  CHECK(spec.support_youngs == 210e9);
  CHECK(spec.support_poisson == 0.3);
  CHECK(spec.punch_youngs == 210e9);
  CHECK(spec.punch_poisson == 0.3);
  const BendingSpec bending = read_bending_spec(ConfigTable::parse("", "test.toml"));
  CHECK(bending.support_youngs == 210e9);
  CHECK(bending.punch_poisson == 0.3);
  // The scene as compression built it before the keys existed: default walls.
  Scene before = make_scene(one_sphere(), model);
  before.walls.push_back(Wall::plane("platform", Vec3(0, 0, 0), Vec3::UnitZ()));
  before.walls.push_back(Wall::plane("punch", Vec3(0, 0, 1e-3), -Vec3::UnitZ()));
  before.particles.position[0].z() -= delta;
  before.particles.prescribed = {1};
  const Simulation old_sim(std::move(before));
  const Vec3 now = force_after_shift(spec, model, -delta);
  CHECK(now.z() == old_sim.particles().force[0].z());
  CHECK(std::abs(now.z() / hertz(model.particle_youngs(), model.poisson, 210e9, 0.3, r, delta) - 1.0) < 1e-12);
}

TEST_CASE("the time-step bound of a wall contact follows the wall material", "[walls][compression]") {
  // One free sphere on the platform: the bound is 2 / sqrt(largest eigenvalue), the tangential mode
  // k_t (1/m + r^2/I) = k_t 3.5 / m with k_t = 8 G* a (the normal mode k_n / m is smaller).
  ModelSpec model = soft_model();
  model.solver.rayleigh_fraction = 10.0;  // the contact bound, not the Rayleigh time, sets the step
  const double r = 0.5e-3, delta = 0.01 * r, a = std::sqrt(r * delta);
  for (const std::string& keys : {std::string(), std::string("platform_youngs_modulus_GPa = 0.01\n"
                                                              "platform_poisson_ratio = 0.25\n")}) {
    const CompressionSpec spec = compression_from(keys);
    double height = 0.0, top = 0.0;
    Scene scene = compression_scene(one_sphere(), model, spec, height, top);
    scene.particles.position[0].z() -= delta;
    const double m = scene.particles.mass[0];
    const Simulation sim(std::move(scene));
    const double e = model.particle_youngs(), nu = model.poisson;
    const double g_star = 1.0 / (2.0 * (2.0 - nu) * (1.0 + nu) / e +
                                 2.0 * (2.0 - spec.support_poisson) * (1.0 + spec.support_poisson) /
                                     spec.support_youngs);
    const double bound = 2.0 / std::sqrt(8.0 * g_star * a * 3.5 / m);
    INFO(keys);
    CHECK(sim.time_step_estimate().limited_by.find("wall contact") != std::string::npos);
    CHECK(std::abs(sim.time_step_estimate().bound / bound - 1.0) < 1e-12);
  }
}

TEST_CASE("bending supports and punch of a configured material", "[walls][bending]") {
  const BendingSpec spec = read_bending_spec(ConfigTable::parse(
      "[bending]\nsupports_youngs_modulus_GPa = 70\nsupports_poisson_ratio = 0.33\npunch_youngs_modulus_GPa = 2\n",
      "test.toml"));
  CHECK(spec.support_youngs == 70e9);
  CHECK(spec.support_poisson == 0.33);
  CHECK(spec.punch_youngs == 2e9);
  CHECK(spec.punch_poisson == 0.3);
  const BendingSpec own =
      read_bending_spec(ConfigTable::parse("[bending]\nwalls_of_particle_material = true\n", "test.toml"));
  CHECK(own.walls_of_particle_material);
}

TEST_CASE("the stress over the packing's own cross-section or the nominal cylinder's", "[compression]") {
  Specimen s = one_sphere();
  s.spec.shape.diameter = 4e-3;  // the nominal cylinder is wider than the packing
  s.particles.add(Vec3(1e-3, 0, 0.5e-3), 0.5e-3, 147.0, 100e6, 0.2);
  const double nominal = compression_area(s, compression_from(""));
  const double own = compression_area(s, compression_from("particle_cross_section = true\n"));
  CHECK(nominal == std::numbers::pi * 2e-3 * 2e-3);
  // Extent in x [-0.5, 1.5] mm, centre 0.5 mm: each sphere reaches 1 mm from the axis.
  CHECK(std::abs(own / (std::numbers::pi * 1e-3 * 1e-3) - 1.0) < 1e-15);
}

TEST_CASE("the peer protocol: constant speed from the first step, no local damping, walls of the particles' "
          "material, the packing's own cross-section",
          "[walls][compression]") {
  const CompressionJob job =
      read_compression_job(std::string(AEROBPM_SOURCE_DIR) + "/configs/compression/peer_protocol.toml");
  CHECK(job.spec.ramp_strain == 0.0);
  CHECK(job.spec.slow_strain == 0.0);
  CHECK(job.spec.slow_unload_strain == 0.0);
  CHECK(job.spec.walls_of_particle_material);
  CHECK(job.spec.particle_cross_section);
  CHECK(job.spec.max_strain == 0.05);
  CHECK_FALSE(job.config.model.effects.damping);
}

namespace {
// A bonded pair standing on the platform: the punch's travel is what its speed integrates to over the simulated
// time, which tells the speed profile apart.
Specimen bonded_pair() {
  Specimen s;
  s.spec.shape = {.diameter = 1e-3, .length = 2e-3, .horizontal = false};
  s.particles.add(Vec3(0, 0, 0.5e-3), 0.5e-3, 147.0, 100e6, 0.2);
  s.particles.add(Vec3(0, 0, 1.6e-3), 0.5e-3, 147.0, 100e6, 0.2);
  s.bonds.add(0, 1, 1.1e-3, 0.4e-3, 100e6, 0.2);
  return s;
}
}  // namespace

TEST_CASE("ramp_strain = 0: the punch moves at its full speed from the first step", "[compression]") {
  // travel = speed * simulated time exactly when the speed never varied.
  const Specimen s = bonded_pair();
  CompressionSpec spec = compression_from("max_strain = 0.01\nstrain_spacing = 0.001\nunload = false\n"
                                          "punch_speed_mm_s = 20\nramp_strain = 0\nslow_strain = 0\n");
  const RunSummary r = run_compression(s, soft_model(), spec).summary;
  CHECK(r.steps > 100);
  CHECK(std::abs(r.simulated_seconds * spec.punch_speed / r.height / r.turn_strain - 1.0) < 1e-9);
  // With a ramp the punch travels less in the same time.
  spec.ramp_strain = 0.005;
  const RunSummary ramped = run_compression(s, soft_model(), spec).summary;
  CHECK(ramped.simulated_seconds * spec.punch_speed / ramped.height / ramped.turn_strain > 1.2);
}

TEST_CASE("the slow start runs at slow_speed_ratio of the punch speed, raised to slow_min_speed, at most the punch's",
          "[compression]") {
  // No ramp: the time to the turn is the integral of H de / v(e) over the speed profile: slow_strain at r v,
  // the transition (v rising linearly in strain from r v to v) in w H ln(1 / r) / ((1 - r) v), the rest at v.
  const Specimen s = bonded_pair();
  const double slow = 0.004, width = 0.002, turn = 0.01;
  auto simulated_time = [&](const std::string& floor_mm_s) {
    const CompressionSpec spec = compression_from(
        "max_strain = 0.01\nstrain_spacing = 0.001\nunload = false\npunch_speed_mm_s = 20\nramp_strain = 0\n"
        "slow_strain = 0.004\nslow_transition_strain = 0.002\nslow_speed_ratio = 0.25\nslow_min_speed_mm_s = " +
        floor_mm_s + "\n");
    const RunSummary r = run_compression(s, soft_model(), spec).summary;
    CHECK(r.turn_strain < turn * 1.001);
    return r.simulated_seconds * spec.punch_speed / r.height;  // strain the punch would travel at full speed
  };
  auto expected = [&](double r) {
    const double transition = r < 1.0 ? width * std::log(1.0 / r) / (1.0 - r) : width;
    return slow / r + transition + (turn - slow - width);
  };
  const double ratio_alone = simulated_time("0"), raised = simulated_time("10"), never_slow = simulated_time("250");
  INFO("full-speed travel in the time to the turn: " << ratio_alone << ", " << raised << ", " << never_slow);
  CHECK(ratio_alone == Approx(expected(0.25)).epsilon(2e-3));  // 0.25 of 20 mm/s: above a floor of 0
  CHECK(raised == Approx(expected(0.5)).epsilon(2e-3));        // 5 mm/s raised to the floor of 10 mm/s
  CHECK(never_slow == Approx(turn).epsilon(2e-3));             // a floor above the punch speed: no slow start
}
