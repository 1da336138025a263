// The time-step bound against the exact largest eigenfrequency of small bonded systems, and energy conservation
// at the step it gives when a few bonds are far stiffer than the rest (as collapsed bonds are).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
// The largest eigenvalue of M^-1 K for the linearised beam bonds at rest (no contacts): degrees of freedom
// (u, theta) per particle; every bond adds its axial, two shear, two bending and its torsion mode, each a rank-one
// term k g g^T (docs/kernel.md, "Time step"). ratio[s] scales the axial stiffness of status s.
double exact_largest_eigenvalue(const Scene& s, const std::array<double, 3>& ratio) {
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  BondStiffness k;
  k.compute(b);
  const Eigen::Index n = static_cast<Eigen::Index>(6 * p.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t q = 0; q < b.size(); ++q) {
    if (b.status[q] == BondStatus::broken) continue;
    const std::uint32_t i = b.first[q], j = b.second[q];
    const Vec3 axis = (p.position[j] - p.position[i]).normalized();
    const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    const double half = 0.5 * b.length0[q];
    // g over (u_i, theta_i, u_j, theta_j).
    auto add = [&](double stiffness, const Vec3& ui, const Vec3& ti, const Vec3& uj, const Vec3& tj) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      g.segment<3>(6 * i) = ui, g.segment<3>(6 * i + 3) = ti, g.segment<3>(6 * j) = uj, g.segment<3>(6 * j + 3) = tj;
      K += stiffness * g * g.transpose();
    };
    const Vec3 zero = Vec3::Zero();
    add(ratio[static_cast<int>(b.status[q])] * k.normal[q], -axis, zero, axis, zero);
    for (const Vec3& e : {e1, e2}) {
      const Vec3 lever = -half * axis.cross(e);  // shear at the centre: e . (du - (L/2) (theta_i + theta_j) x n)
      add(k.shear[q], -e, lever, e, lever);
      add(k.bending[q], zero, -e, zero, e);
    }
    add(k.torsion[q], zero, -axis, zero, axis);
  }
  Eigen::VectorXd scale(n);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) scale(6 * i + c) = 1.0 / std::sqrt(p.mass[i]), scale(6 * i + 3 + c) = 1.0 / std::sqrt(p.inertia[i]);
  const Eigen::MatrixXd a = scale.asDiagonal() * K * scale.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// The bound of the previous kernel: each particle's mass and inertia split evenly among its bonds.
double even_split_bound(const Scene& s, const std::array<double, 3>& ratio) {
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  BondStiffness k;
  k.compute(b);
  std::vector<double> deg(p.size(), 0.0);
  for (std::size_t q = 0; q < b.size(); ++q) deg[b.first[q]] += 1.0, deg[b.second[q]] += 1.0;
  double worst = 0.0;
  for (std::size_t q = 0; q < b.size(); ++q) {
    const std::uint32_t i = b.first[q], j = b.second[q];
    const double wm = deg[i] / p.mass[i] + deg[j] / p.mass[j], wi = deg[i] / p.inertia[i] + deg[j] / p.inertia[j];
    const double half = 0.5 * b.length0[q];
    worst = std::max({worst, ratio[static_cast<int>(b.status[q])] * k.normal[q] * wm,
                      k.shear[q] * (wm + half * half * wi) + k.bending[q] * wi, k.torsion[q] * wi});
  }
  return 2.0 / std::sqrt(worst);
}

using test::bonds_only;
}  // namespace

TEST_CASE("time step: equal bonds share each particle's mass evenly, as before", "[time_step]") {
  // A regular cubic lattice bonded to its six axis neighbours only: every bond alike.
  Scene s = bonds_only(test::bonded_block(4, 4, 4, 1, 0.0, 1.2));
  s.bond_law = LinearElasticLaw{};
  const Simulation sim(s);
  const double even = even_split_bound(s, {1.0, 1.0, 0.0});
  CHECK(std::abs(sim.time_step_estimate().bound / even - 1.0) < 1e-12);
  CHECK(sim.time_step_estimate().bound <= 2.0 / std::sqrt(exact_largest_eigenvalue(s, {1.0, 1.0, 0.0})));
}

TEST_CASE("time step: with stiff collapsed bonds among intact ones the bound stays above the exact frequency",
          "[time_step]") {
  // 27 particles bonded to neighbours within 1.5 spacings; every fifth bond collapsed with alpha = 100 (as many
  // bonds of a compressed specimen are). The law's ratios: intact 1, collapsed alpha.
  Scene s = bonds_only(test::bonded_block(3, 3, 3, 4));
  const double alpha = 100.0;
  s.bond_law = AerogelLaw{0.0352, -0.3, alpha};
  for (std::size_t q = 0; q < s.bonds.size(); q += 5) s.bonds.status[q] = BondStatus::collapsed;
  const Simulation sim(s);
  REQUIRE(sim.count_bonds(BondStatus::collapsed) == (s.bonds.size() + 4) / 5);
  const std::array<double, 3> ratio{1.0, alpha, 0.0};
  const double exact = 2.0 / std::sqrt(exact_largest_eigenvalue(s, ratio));
  const double split = sim.time_step_estimate().bound, even = even_split_bound(s, ratio);
  INFO("exact 2/omega_max " << exact << " s, stiffness-shared bound " << split << " s, even split " << even << " s");
  CHECK(split <= exact);        // still a bound: leapfrog at dt < split is stable
  CHECK(split >= 1.5 * even);   // and far less pessimistic than the even split (measured: 2.04x)
  CHECK(split >= 0.5 * exact);  // within 2x of the exact limit (measured: 0.65)
}

TEST_CASE("time step: a bond that collapses moves its particles' shares at once", "[time_step]") {
  // The block squeezed between its prescribed top and bottom layers (no contacts, so between full estimates only
  // the bonds' states change): after each change the step must not exceed the one a full estimate of that state
  // gives (it may be smaller: it keeps the earlier, larger maxima).
  Simulation sim(test::squeezed_block());
  const std::size_t checks = test::for_each_collapse(sim, 40, 200000, [](const Simulation& now) {
    Simulation fresh(now);
    fresh.update_time_step();
    CHECK(now.time_step() <= fresh.time_step() * (1.0 + 1e-12));
  });
  CHECK(sim.count_bonds(BondStatus::collapsed) >= 40);
  CHECK(checks >= 10);
}

namespace {
struct Trace {
  double drift, fluctuation;  // |mean of last tenth - mean of first tenth| / mean; std deviation / mean
};
// The paper's law with alpha = 66 and every fifth bond collapsed, shaken well below the yield strain, run for
// `duration` at time_step_safety = safety. A collapsed bond is a spring of alpha k_n below its largest
// compression and exerts nothing beyond it, where that largest compression moves: the stored energy is zero
// where the law's state changes, so the motion conserves the total energy.
Scene collapsed_block(double alpha) {
  Scene s = bonds_only(test::bonded_block(4, 4, 4, 7));
  s.bond_law = AerogelLaw{0.0352, -0.3, alpha};
  for (std::size_t q = 0; q < s.bonds.size(); q += 5) s.bonds.status[q] = BondStatus::collapsed;
  return s;
}

Trace stiff_and_soft(double safety, double duration, double* bound = nullptr) {
  Scene s = collapsed_block(66.0);
  s.solver.time_step_safety = safety;
  test::shake(s, 1e-3, 5.0, 11);
  Simulation sim(s);
  if (bound) *bound = sim.time_step_estimate().bound / even_split_bound(s, {1.0, 66.0, 0.0});
  const auto steps = static_cast<std::uint64_t>(duration / sim.time_step());
  std::vector<double> e;
  for (std::uint64_t k = 0; k < steps; k += steps / 2000) {
    sim.advance(steps / 2000);
    e.push_back(sim.energy().total());
  }
  const std::size_t tenth = e.size() / 10;
  double a = 0.0, z = 0.0, mean = 0.0, var = 0.0;
  for (std::size_t k = 0; k < tenth; ++k) a += e[k] / tenth, z += e[e.size() - 1 - k] / tenth;
  for (double v : e) mean += v / e.size();
  for (double v : e) var += (v - mean) * (v - mean) / e.size();
  return {std::abs(z - a) / a, std::sqrt(var) / mean};
}
}  // namespace

TEST_CASE("time step: undamped collapsed and intact bonds conserve energy at the shared-mass step",
          "[time_step][energy]") {
  // At the default safety the energy must not drift, and its fluctuation must be the integrator's O(dt^2) one
  // (about 4x smaller at half the step), not the growth of an unstable mode.
  const Scene probe = collapsed_block(66.0);
  const double duration = 4e4 * Simulation(probe).time_step();
  double gain = 0.0;
  const Trace full = stiff_and_soft(probe.solver.time_step_safety, duration, &gain);
  const Trace half = stiff_and_soft(0.5 * probe.solver.time_step_safety, duration);
  INFO("bound / even split " << gain << "; drift " << full.drift << " (half step " << half.drift
                             << "), fluctuation " << full.fluctuation << " (half step " << half.fluctuation << ")");
  CHECK(gain >= 1.3);
  CHECK(full.drift <= 1e-3);
  CHECK(full.fluctuation <= 0.01);
  CHECK(full.fluctuation / half.fluctuation > 3.0);
  CHECK(full.fluctuation / half.fluctuation < 5.0);
}
