// Hard cases stay numerically stable: every value finite, the energy bounded by what the walls put in, and the
// bond law still exact for every bond at the end.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
Scene block_between_plates(const std::vector<double>& law, std::uint64_t seed) {
  Scene s = test::bonded_block(6, 6, 8, seed);
  s.bond_law = AerogelLaw{law[0], law[1], law[2]};
  const double r = s.particles.radius[0];
  s.walls.push_back(Wall::plane("platform", Vec3(0, 0, -r), Vec3::UnitZ()));
  s.walls.push_back(Wall::plane("punch", Vec3(0, 0, 7 * 370e-6 + r), -Vec3::UnitZ()));
  s.effects.damping = true;
  return s;
}

bool all_finite(const Simulation& sim) {
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.angular_velocity[i].allFinite() ||
        !p.force[i].allFinite())
      return false;
  return true;
}

// Every bond's normal force against the closed form of its state (docs/model.md section 3); returns the worst error
// relative to the bond's yield force.
double worst_law_error(const Simulation& sim) {
  const Bonds& b = sim.bonds();
  const auto& law = std::get<AerogelLaw>(sim.scene().bond_law);
  const double eps_y = law.eps_y, beta = law.beta, alpha = law.alpha, c_col = eps_y * (1.0 - 1.0 / beta);
  double worst = 0.0;
  for (std::size_t q = 0; q < b.size(); ++q) {
    const Vec3 d = sim.particles().position[b.second[q]] - sim.particles().position[b.first[q]];
    const double c = (b.length0[q] - d.norm()) / b.length0[q], e = b.youngs_modulus[q];
    const double c_max = b.max_compression[q];
    REQUIRE(c_max >= c);
    REQUIRE((b.status[q] == BondStatus::collapsed) == (c_max >= c_col));
    const double sigma = c_max >= c_col ? -alpha * e * (c_max - c)
                         : c <= eps_y   ? e * c
                                        : e * eps_y + beta * e * (c - eps_y);
    const double area = std::numbers::pi * b.radius[q] * b.radius[q];
    const double fn = sim.bond_slots().force[q].dot(d.normalized());
    worst = std::max(worst, std::abs(fn - sigma * area) / (e * eps_y * area));
  }
  return worst;
}

struct Outcome {
  double energy_excess;  // max of (E(t) - E(0) - W(t)) / max(E(0) + W(t)): > 0 would mean energy from nowhere
  double law_error;
  std::size_t collapsed;
};

// Squeezes by `strain` at `speed`, then lifts the punch back; tracks the energy balance with the walls' work.
Outcome squeeze_and_release(Scene s, double strain, double speed) {
  Simulation sim(std::move(s));
  const double height = sim.scene().walls[1].point.z() - sim.scene().walls[0].point.z();
  const double e0 = sim.energy().total();
  double work = 0.0, excess = 0.0;
  auto advance = [&](double v, double distance) {
    sim.wall(1).velocity = Vec3(0, 0, v);
    double moved = 0.0;
    while (moved < distance) {
      const double p_before = -sim.scene().walls[1].force.dot(sim.scene().walls[1].velocity);
      sim.step();
      const double p_after = -sim.scene().walls[1].force.dot(sim.scene().walls[1].velocity);
      work += 0.5 * (p_before + p_after) * sim.time_step();
      moved += std::abs(v) * sim.time_step();
      if (sim.step_count() % 200 == 0) {
        REQUIRE(all_finite(sim));
        const double e = sim.energy().total();
        excess = std::max(excess, (e - e0 - work) / std::max(e0 + work, 1e-30));
      }
    }
  };
  advance(-speed, strain * height);
  advance(+speed, 0.5 * strain * height);
  REQUIRE(all_finite(sim));
  return {excess, worst_law_error(sim), sim.count_bonds(BondStatus::collapsed)};
}
}  // namespace

TEST_CASE("hard case: alpha = 100 (very stiff interlocking)", "[hard]") {
  const Outcome o = squeeze_and_release(block_between_plates({0.0352, -0.3, 100.0}, 1), 0.25, 1.0);
  CHECK(o.collapsed > 50);
  CHECK(o.energy_excess <= 0.02);
  CHECK(o.law_error <= 1e-9);
}

TEST_CASE("hard case: beta = -5 (abrupt softening)", "[hard]") {
  const Outcome o = squeeze_and_release(block_between_plates({0.0352, -5.0, 30.0}, 2), 0.25, 1.0);
  CHECK(o.collapsed > 50);
  CHECK(o.energy_excess <= 0.02);
  CHECK(o.law_error <= 1e-9);
}

TEST_CASE("hard case: bond moduli from 0.1 to 100 MPa in one specimen", "[hard]") {
  Scene s = block_between_plates({0.0352, -0.3, 30.0}, 3);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(std::log(0.1e6), std::log(100e6));
  for (auto& e : s.bonds.youngs_modulus) e = std::exp(u(rng));
  const Outcome o = squeeze_and_release(s, 0.25, 0.5);
  CHECK(o.collapsed > 50);
  CHECK(o.energy_excess <= 0.02);
  CHECK(o.law_error <= 1e-9);
}

TEST_CASE("hard case: particles overlapping at the start", "[hard]") {
  // Neighbours 250 um apart with radius 152.5 um: every bonded pair overlaps by 18 % of the radius.
  Scene s = test::bonded_block(5, 5, 5, 5);
  for (auto& x : s.particles.position) x *= 250.0 / 370.0;
  for (std::size_t q = 0; q < s.bonds.size(); ++q)
    s.bonds.length0[q] = (s.particles.position[s.bonds.second[q]] - s.particles.position[s.bonds.first[q]]).norm();
  s.effects.wall_contacts = false;
  Simulation sim(s);
  const double e0 = sim.energy().total();
  REQUIRE(sim.active_contacts() > 100);
  double e_max = 0.0;
  for (int k = 0; k < 20; ++k) {
    sim.advance(500);
    REQUIRE(all_finite(sim));
    e_max = std::max(e_max, sim.energy().total());
  }
  CHECK(e_max <= 1.02 * e0);  // the contacts release energy, they do not create it
  CHECK(worst_law_error(sim) <= 1e-9);
}

TEST_CASE("hard case: a bond shortened to 60 % strain, then released", "[hard]") {
  Scene s = test::bonded_pair();
  s.particles.prescribed = {1, 1};
  s.effects.particle_contacts = true;
  Simulation sim(s);
  const double l0 = s.bonds.length0[0];
  auto& p = sim.particles();
  const int steps = 4000;
  for (int k = 1; k <= steps; ++k) {
    const double target = l0 * (1.0 - 0.6 * k / steps);
    p.velocity[1] = Vec3((target - p.position[1].x()) / sim.time_step(), 0, 0);
    sim.step();
  }
  REQUIRE(sim.bonds().status[0] == BondStatus::collapsed);
  REQUIRE(sim.active_contacts() == 1);  // the spheres overlap by about one radius
  CHECK(worst_law_error(sim) <= 1e-9);
  p.prescribed = {0, 0};
  p.velocity[1].setZero();
  const double e0 = sim.energy().total();
  for (int k = 0; k < 20; ++k) {
    sim.advance(1000);
    REQUIRE(all_finite(sim));
    CHECK(sim.energy().total() <= 1.02 * e0);
  }
  CHECK(worst_law_error(sim) <= 1e-9);
}

// The calibration box's corner (eps_y 0.603 %, beta -0.0113, alpha 298.9) on a pair: the bond yields at almost no
// stress and collapses only at 54 % strain, so its spheres are pushed until their centres nearly meet. There the
// collapsed bond's pull is no longer one-sided: it draws the centres towards each other from either side, a spring
// of alpha k_n through the point where they coincide, which holds nearly all of both spheres' mass. The element
// bound is then exact for that mode, and Cundall's damping, which opposes the velocity, makes its force (1 +
// lambda) times larger in the fastest mode (the velocity's sign alternates each step): without that factor in the
// step the pair runs at omega dt = 0.8 * 2 * sqrt(1.7) = 2.09 and its oscillation grows 1.5-fold per step.
TEST_CASE("hard case: a collapsed bond whose spheres' centres meet, at the default safety with local damping",
          "[hard]") {
  test::TestMaterial m;
  m.particle_e = 0.3 * m.bond_e;  // the configs' particle_youngs_ratio: the contact is then far softer than the bond
  Scene s = test::bonded_pair(370e-6, m);
  s.bond_law = AerogelLaw{0.00603, -0.0113, 298.9};
  s.effects.particle_contacts = true;
  s.effects.damping = true;
  s.particles.prescribed = {1, 1};
  Simulation sim(s);
  const double l0 = s.bonds.length0[0];
  auto& p = sim.particles();
  const int steps = 8000;
  for (int k = 1; k <= steps; ++k) {  // to 99.9 % strain: the centres 0.37 um apart
    const double target = l0 * (1.0 - 0.999 * k / steps);
    p.velocity[1] = Vec3((target - p.position[1].x()) / sim.time_step(), 0, 0);
    sim.step();
  }
  REQUIRE(sim.bonds().status[0] == BondStatus::collapsed);
  p.prescribed = {0, 0};
  p.velocity[0].setZero();
  p.velocity[1] = Vec3(0.0, 1e-3, 0.0);  // a small lateral push: the centres pass beside each other
  sim.update_time_step();

  // The pair's axial mode, exactly: omega^2 = (alpha k_n + k_contact) (1/m_0 + 1/m_1).
  const double k_n = std::numbers::pi * s.bonds.radius[0] * s.bonds.radius[0] * s.bonds.youngs_modulus[0] / l0;
  const double omega2 = (298.9 * k_n + sim.pair_slots().stiffness[0]) * (1.0 / p.mass[0] + 1.0 / p.mass[1]);
  CHECK(sim.time_step() * std::sqrt((1.0 + s.solver.local_damping) * omega2) < 2.0);

  const double e0 = sim.energy().total();
  for (int k = 0; k < 40; ++k) {
    sim.advance(500);  // throws SimulationError if a sphere runs away
    REQUIRE(all_finite(sim));
    CHECK(sim.energy().total() <= 1.02 * e0);
  }
  CHECK(worst_law_error(sim) <= 1e-9);
}
