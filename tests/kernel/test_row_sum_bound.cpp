// The row-sum time-step bound (kernel/row_sum_bound.hpp): its stiffness is the kernel's own (finite differences of
// the forces of one step), its absolute value dominates |K|, and its eigenvalue bounds the exact largest one of
// M^-1 K, closer than the element bound once stiff bonds meet at the same particles.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "kernel/row_sum_bound.hpp"
#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
using Matrix = Eigen::MatrixXd;

ContactState contacts_of(const Simulation& sim) {
  ContactState c;
  if (sim.scene().effects.particle_contacts) c.pairs = &sim.pairs(), c.pair_slots = &sim.pair_slots();
  if (sim.scene().effects.wall_contacts) c.wall_pairs = &sim.wall_pairs(), c.wall_slots = &sim.wall_slots();
  return c;
}

std::array<double, 3> ratios(const Scene& s) { return status_stiffness_ratios(s.bond_law); }

// K from the kernel itself: one step from the state with one degree of freedom moving by h; the forces after the
// step, minus those of the same step without the motion, are -K h e_r to first order.
Matrix finite_difference_stiffness(const Scene& s, double h) {
  const Simulation probe(s);
  const double dt = probe.time_step();
  const std::size_t n = kDofs * s.particles.size();
  auto forces_after_step = [&](std::size_t r) {
    Scene moved = s;
    if (r < n) {
      Vec3& v = r % kDofs < 3 ? moved.particles.velocity[r / kDofs] : moved.particles.angular_velocity[r / kDofs];
      v[static_cast<int>(r % 3)] = h / dt;
    }
    Simulation sim(moved);
    sim.step();
    Eigen::VectorXd f(n);
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      f.segment<3>(kDofs * i) = sim.particles().force[i], f.segment<3>(kDofs * i + 3) = sim.particles().moment[i];
    return f;
  };
  const Eigen::VectorXd base = forces_after_step(n);
  Matrix k(n, n);
  for (std::size_t r = 0; r < n; ++r) k.col(static_cast<Eigen::Index>(r)) = -(forces_after_step(r) - base) / h;
  return k;
}

// The assembled stiffness as a dense matrix (products with unit vectors), signed or absolute.
Matrix assembled_matrix(const AssembledStiffness& k, bool absolute) {
  const std::size_t n = k.dofs();
  Matrix m(n, n);
  std::vector<double> z(n, 0.0), y(n);
  for (std::size_t c = 0; c < n; ++c) {
    z[c] = 1.0;
    k.multiply(z, y, absolute);
    for (std::size_t r = 0; r < n; ++r) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = y[r];
    z[c] = 0.0;
  }
  return m;
}

double largest_eigenvalue(const Matrix& k, const Scene& s) {
  Eigen::VectorXd scale(k.rows());
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (int c = 0; c < 3; ++c)
      scale(kDofs * i + c) = 1.0 / std::sqrt(s.particles.mass[i]),
      scale(kDofs * i + 3 + c) = 1.0 / std::sqrt(s.particles.inertia[i]);
  const Matrix a = scale.asDiagonal() * (0.5 * (k + k.transpose())) * scale.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Matrix>(a, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

BondStiffness stiffness_of(const Bonds& b) {
  BondStiffness k;
  k.compute(b);
  return k;
}

using test::bonds_only;

// A block whose neighbours along the axes touch by `overlap` (bonds at rest at the squeezed spacing), with
// contacts on, no damping and no rolling resistance (neither is a stiffness).
Scene touching_block(double overlap) {
  Scene s = test::bonded_block(3, 3, 3, 5, 0.001);
  const double spacing = 2.0 * s.particles.radius[0] - overlap, scale = spacing / 370e-6;
  for (auto& x : s.particles.position) x *= scale;
  for (auto& l : s.bonds.length0) l *= scale;
  s.effects = Effects{};
  s.effects.rolling_resistance = false;
  s.contact_law.restitution = 1.0;
  s.contact_law.damping = hertz_damping_for_restitution(1.0);
  s.bond_law = LinearElasticLaw{};
  return s;
}
}  // namespace

TEST_CASE("row-sum bound: the assembled stiffness is the kernel's linearised one", "[time_step]") {
  SECTION("beam bonds at rest: axial, shear with its lever, bending, torsion") {
    Scene s = bonds_only(test::bonded_block(3, 3, 2, 3));
    s.bond_law = LinearElasticLaw{};
    const Simulation sim(s);
    const Matrix fd = finite_difference_stiffness(s, 1e-11);
    const Matrix k = assembled_matrix(AssembledStiffness(s, stiffness_of(sim.scene().bonds), {1, 1, 0}, {}), false);
    INFO("relative difference " << (fd - k).norm() / k.norm());
    CHECK((fd - k).norm() <= 1e-6 * k.norm());
  }
  SECTION("with Hertz-Mindlin contacts (levers = radii)") {
    // 2 um overlap: the contacts' stress term (F / d, left out of the bound as of the element bound) is ~0.4 %
    // of their stiffness, the rest must agree.
    const Scene s = touching_block(2e-6);
    const Simulation sim(s);
    REQUIRE(sim.active_contacts() >= 30);
    const Matrix fd = finite_difference_stiffness(s, 1e-12);
    const Matrix k = assembled_matrix(
        AssembledStiffness(s, stiffness_of(sim.scene().bonds), {1, 1, 0}, contacts_of(sim)), false);
    const Matrix bonds = assembled_matrix(AssembledStiffness(s, stiffness_of(sim.scene().bonds), {1, 1, 0}, {}),
                                          false);
    INFO("relative difference " << (fd - k).norm() / (k - bonds).norm() << " of the contacts' part");
    CHECK((fd - k).norm() <= 0.01 * (k - bonds).norm());
    CHECK((k - bonds).norm() >= 0.05 * k.norm());  // the contacts matter in this scene
  }
}

TEST_CASE("row-sum bound: a wall contact's stiffness is the kernel's (tilted plane)", "[time_step]") {
  // One sphere pressed 2 um into a tilted plane: normal Hertz and tangential Mindlin with the lever r - overlap/2.
  Scene s = test::bonded_pair();
  s.bonds = Bonds{};
  s.particles = Particles{};
  const double r = 152.5e-6, overlap = 2e-6;
  const Vec3 normal = Vec3(0.3, -0.4, 0.866).normalized();
  s.particles.add(normal * (r - overlap), r, 147.0, 100e6, 0.2);
  s.particles.prescribed[0] = 1;  // held where it is: alone, the contact force would throw it off in one step
  s.walls.push_back(Wall::plane("plane", Vec3::Zero(), normal));
  s.effects = Effects{};
  s.effects.particle_contacts = false;
  s.effects.rolling_resistance = false;
  s.contact_law.damping = 0.0;
  const Simulation sim(s);
  REQUIRE(sim.active_contacts() == 1);
  const Matrix fd = finite_difference_stiffness(s, 1e-12);
  const Matrix k = assembled_matrix(AssembledStiffness(s, BondStiffness{}, {1, 1, 0}, contacts_of(sim)), false);
  INFO("relative difference " << (fd - k).norm() / k.norm());
  CHECK((fd - k).norm() <= 1e-5 * k.norm());  // measured 1e-7: a plane has no stress term
}

TEST_CASE("row-sum bound: its absolute stiffness dominates |K| entry by entry", "[time_step]") {
  Scene s = touching_block(2e-6);
  s.bond_law = AerogelLaw{0.0352, -0.3, 60.0};
  for (std::size_t q = 0; q < s.bonds.size(); q += 3) s.bonds.status[q] = BondStatus::collapsed;
  const Simulation sim(s);
  const AssembledStiffness k(s, stiffness_of(sim.scene().bonds), ratios(s), contacts_of(sim));
  const Matrix signed_k = assembled_matrix(k, false), abs_k = assembled_matrix(k, true);
  const double tol = 1e-12 * signed_k.cwiseAbs().maxCoeff();
  CHECK((abs_k - signed_k.cwiseAbs()).minCoeff() >= -tol);
  CHECK((abs_k - abs_k.transpose()).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("row-sum bound: above the exact eigenvalue, falling with each power step, closer than the element bound",
          "[time_step]") {
  // 27 particles bonded within 1.5 spacings, a share of the bonds collapsed with alpha = 100.
  for (const std::size_t every : {5, 2, 1}) {
    Scene s = bonds_only(test::bonded_block(3, 3, 3, 4));
    s.bond_law = AerogelLaw{0.0352, -0.3, 100.0};
    for (std::size_t q = 0; q < s.bonds.size(); q += every) s.bonds.status[q] = BondStatus::collapsed;
    const Simulation sim(s);
    const BondStiffness bk = stiffness_of(sim.scene().bonds);
    const double exact = largest_eigenvalue(assembled_matrix(AssembledStiffness(s, bk, ratios(s), {}), false), s);
    const double element = estimate_time_step(s, bk, ratios(s), {}).element;
    double previous = std::numeric_limits<double>::infinity();
    for (const int steps : {0, 1, 2, 4, 8}) {
      // Each weighting on its own: Gershgorin's with no power step, the refined one after them.
      const RowSumBound b = row_sum_bound(s, bk, ratios(s), {}, steps);
      const double rows = steps == 0 ? b.gershgorin.eigenvalue : b.refined.eigenvalue;
      INFO("every " << every << "th bond collapsed, " << steps << " power steps: exact / rows " << exact / rows
                    << ", exact / element " << exact / element);
      CHECK(rows >= exact * (1.0 - 1e-12));
      CHECK(rows <= previous * (1.0 + 1e-12));
      previous = rows;
    }
    // Measured 2 / sqrt(eigenvalue) against the exact limit, element bound -> 2 power steps: see docs/kernel.md.
    const double rows2 = row_sum_bound(s, bk, ratios(s), {}, 2).eigenvalue;
    INFO("every " << every << "th: dt bound / exact limit, element " << std::sqrt(exact / element) << ", rows "
                  << std::sqrt(exact / rows2));
    if (every <= 2) CHECK(std::sqrt(exact / rows2) >= 1.2 * std::sqrt(exact / element));
  }
}

TEST_CASE("row-sum bound: a bond that collapses raises the rows of its ends at once", "[time_step]") {
  Scene s = bonds_only(test::bonded_block(3, 3, 3, 8));
  s.bond_law = AerogelLaw{0.0352, -0.3, 60.0};
  const Simulation sim(s);
  const BondStiffness bk = stiffness_of(sim.scene().bonds);
  RowSumBound bound = row_sum_bound(s, bk, ratios(s), {}, 2);
  // Collapse bonds one by one; after each the raised bound must still bound the exact eigenvalue of the state.
  for (std::size_t q = 0; q < s.bonds.size(); q += 2) {
    s.bonds.status[q] = BondStatus::collapsed;
    raise_for_bond(bound, s, bk, q, ratios(s)[1] - ratios(s)[0]);
    const double exact = largest_eigenvalue(assembled_matrix(AssembledStiffness(s, bk, ratios(s), {}), false), s);
    CHECK(bound.eigenvalue >= exact * (1.0 - 1e-12));
  }
}


TEST_CASE("row-sum bound: in a squeeze, the step after each collapse stays within the exact limit", "[time_step]") {
  // The block squeezed between its prescribed top and bottom layers with the row sums on and no full estimate after
  // the first, so that only the updates on state changes move the step.
  Scene s = test::squeezed_block();
  s.solver.time_step_power_steps = 1;
  Simulation sim(s);
  const BondStiffness bk = stiffness_of(sim.scene().bonds);
  const std::size_t checks = test::for_each_collapse(sim, 40, 200000, [&](const Simulation& now) {
    const Scene& state = now.scene();
    const double exact =
        largest_eigenvalue(assembled_matrix(AssembledStiffness(state, bk, ratios(state), {}), false), state);
    CHECK(now.time_step() / state.solver.time_step_safety <= 2.0 / std::sqrt(exact) * (1.0 + 1e-12));
  });
  CHECK(sim.count_bonds(BondStatus::collapsed) >= 40);
  CHECK(checks >= 10);
}
