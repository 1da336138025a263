// Bitwise reproducibility: across OpenMP thread counts, and when an effect that cannot act is switched off.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "kernel/parallel.hpp"
#include "kernel/simulation.hpp"
#include "tests/kernel/reference_forces.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// A bonded block squeezed between two planes and shaken, so that bonds collapse and particles touch.
Scene squeezed_block() {
  Scene s = test::bonded_block(8, 8, 6, 3);
  const double r = s.particles.radius[0], top = 5 * 370e-6;
  s.walls.push_back(Wall::plane("platform", Vec3(0, 0, -r), Vec3::UnitZ()));
  s.walls.push_back(Wall::plane("punch", Vec3(0, 0, top + r), -Vec3::UnitZ()));
  s.walls[1].velocity = Vec3(0, 0, -3.0);
  test::shake(s, 0.5, 2000.0, 9);
  return s;
}

// Runs on `threads` threads, with every loop parallel however short.
Simulation run(Scene s, int threads, std::uint64_t steps) {
  const int before = omp_get_max_threads();
  const std::size_t threshold = kParallelThreshold;
  omp_set_num_threads(threads);
  kParallelThreshold = 0;
  Simulation sim(std::move(s));
  sim.advance(steps);
  omp_set_num_threads(before);
  kParallelThreshold = threshold;
  return sim;
}
}  // namespace

TEST_CASE("1 and 2 threads give bitwise identical states after 1000 steps", "[determinism]") {
  const Simulation one = run(squeezed_block(), 1, 1000);
  const Simulation two = run(squeezed_block(), 2, 1000);
  REQUIRE(one.count_bonds(BondStatus::collapsed) > 0);  // the scene exercises plasticity
  REQUIRE(one.active_contacts() > 0);                   // and contacts
  CHECK(same_bits(one.particles().position, two.particles().position));
  CHECK(same_bits(one.particles().velocity, two.particles().velocity));
  CHECK(same_bits(one.particles().angular_velocity, two.particles().angular_velocity));
  CHECK(same_bits(one.bonds().tangential_force, two.bonds().tangential_force));
  CHECK(same_bits(one.bonds().max_compression, two.bonds().max_compression));
  CHECK(one.scene().walls[1].force == two.scene().walls[1].force);
  CHECK(one.time() == two.time());
}

// The contact list (solver.contact_gap_ratio) leaves out only pairs that cannot touch and keeps the order of the
// Verlet list's pairs, so the sums of the gather are the same.
TEST_CASE("a run on the contact list equals the run on the whole Verlet list bit for bit", "[determinism]") {
  Scene s = squeezed_block(), all = s;
  s.solver.contact_gap_ratio = 0.02;
  all.solver.contact_gap_ratio = 0.0;  // the contact loop on every pair of the Verlet list
  const Simulation whole = run(all, 2, 1000);
  REQUIRE(whole.contact_list_refreshes() == 0);
  const Simulation one = run(s, 1, 1000), two = run(s, 2, 1000);
  REQUIRE(one.count_bonds(BondStatus::collapsed) > 0);
  REQUIRE(one.active_contacts() > 50);
  REQUIRE(one.contact_list_refreshes() > one.neighbor_builds());
  REQUIRE(one.pairs().size() < one.verlet_pairs().size());
  for (const Simulation* sim : {&one, &two}) {
    CHECK(same_bits(whole.particles().position, sim->particles().position));
    CHECK(same_bits(whole.particles().velocity, sim->particles().velocity));
    CHECK(same_bits(whole.particles().angular_velocity, sim->particles().angular_velocity));
    CHECK(same_bits(whole.bonds().tangential_force, sim->bonds().tangential_force));
    CHECK(whole.scene().walls[1].force == sim->scene().walls[1].force);
    CHECK(whole.time_step() == sim->time_step());
  }
}

TEST_CASE("switching off particle contacts where no particles touch changes no bit", "[determinism]") {
  // Bonded neighbours sit 370 um apart with radii 152.5 um: a 65 um gap that a gentle shake never closes.
  Scene on = test::bonded_block(6, 6, 6, 4, 0.02);
  test::shake(on, 0.01, 10.0, 2);
  on.effects.wall_contacts = false;
  on.solver.skin_ratio = 0.5;  // a wide skin puts the bonded neighbours into the Verlet list
  on.solver.contact_gap_ratio = 0.0;  // and the contact loop runs on all of it
  Scene off = on;
  off.effects.particle_contacts = false;
  const Simulation a = run(on, 2, 2000);
  const Simulation b = run(off, 2, 2000);
  REQUIRE(a.active_contacts() == 0);
  REQUIRE(a.pairs().size() > 0);  // the Verlet list had candidates; they just never touched
  CHECK(a.time_step() == b.time_step());
  CHECK(same_bits(a.particles().position, b.particles().position));
  CHECK(same_bits(a.particles().velocity, b.particles().velocity));
  CHECK(same_bits(a.particles().angular_velocity, b.particles().angular_velocity));
}

namespace {
struct BondPass {
  Bonds bonds;
  BondSlots slots;
  BondPassResult result;
};
template <bool Packs, bool Breakage>
BondPass bond_pass(const Scene& s, double dt, double break_strain) {
  BondPass r{s.bonds, {}, {}};
  BondStiffness k;
  k.compute(r.bonds);
  r.slots.resize(r.bonds.size());
  const std::vector<double> weight(r.bonds.size(), 1.0);
  const AerogelLaw law = std::get<AerogelLaw>(s.bond_law);
  r.result = Packs ? compute_bond_forces<AerogelLaw, Breakage>(law, r.bonds, k, s.particles, dt, break_strain,
                                                               weight.data(), r.slots)
                   : compute_bond_forces_one_by_one<AerogelLaw, Breakage>(law, r.bonds, k, s.particles, dt,
                                                                          break_strain, weight.data(), r.slots);
  return r;
}
template <bool Breakage>
void check_packs_equal_one_by_one(const Scene& s, double dt, double break_strain) {
  const BondPass a = bond_pass<true, Breakage>(s, dt, break_strain);
  const BondPass b = bond_pass<false, Breakage>(s, dt, break_strain);
  CHECK(a.result.status_changes == b.result.status_changes);
  CHECK(a.result.max_axial_eigenvalue == b.result.max_axial_eigenvalue);
  CHECK(same_bits(a.slots.force, b.slots.force));
  CHECK(same_bits(a.slots.moment_first, b.slots.moment_first));
  CHECK(same_bits(a.slots.moment_second, b.slots.moment_second));
  CHECK(same_bits(a.bonds.status, b.bonds.status));
  CHECK(same_bits(a.bonds.max_compression, b.bonds.max_compression));
  CHECK(same_bits(a.bonds.tangential_force, b.bonds.tangential_force));
  CHECK(same_bits(a.bonds.bending_moment, b.bonds.bending_moment));
  CHECK(same_bits(a.bonds.torsion_moment, b.bonds.torsion_moment));
}
}  // namespace

TEST_CASE("the bond loop over packs of bonds equals the one-bond-at-a-time loop bit for bit", "[determinism]") {
  // A loaded state: collapsed bonds, stored shear and bending, spinning particles, a bond count that leaves a
  // partly filled last pack.
  const Simulation sim = run(squeezed_block(), 1, 1000);
  Scene s = sim.scene();
  REQUIRE(s.bonds.size() % simd::kLanes != 0);
  REQUIRE(sim.count_bonds(BondStatus::collapsed) > 0);
  const double dt = sim.time_step();
  SECTION("one step, no breakage") { check_packs_equal_one_by_one<false>(s, dt, 0.0); }
  SECTION("dt = 0 (state evaluation)") { check_packs_equal_one_by_one<false>(s, 0.0, 0.0); }
  SECTION("with breakage: some bonds break now, some were broken before") {
    std::vector<double> tension;
    for (std::size_t q = 0; q < s.bonds.size(); ++q)
      tension.push_back((s.particles.position[s.bonds.second[q]] - s.particles.position[s.bonds.first[q]]).norm() /
                            s.bonds.length0[q] - 1.0);
    std::vector<double> sorted = tension;
    std::sort(sorted.begin(), sorted.end());
    const double break_strain = sorted[sorted.size() * 9 / 10];  // the most stretched 10 % break
    REQUIRE(break_strain > 0.0);
    for (std::size_t q = 0; q < s.bonds.size(); q += 17) s.bonds.status[q] = BondStatus::broken;
    check_packs_equal_one_by_one<true>(s, dt, break_strain);
    CHECK(bond_pass<true, true>(s, dt, break_strain).result.status_changes > s.bonds.size() / 20);
  }
}

namespace {
struct PairPass {
  std::vector<Vec3> spring;
  ContactSlots slots;
};
template <bool Packs, bool Rolling>
PairPass pair_pass(const Simulation& sim, const std::vector<Vec3>& spring, double dt) {
  const Scene& s = sim.scene();
  PairConstants pc;
  pc.compute(sim.pairs(), s.particles);
  PairPass r{spring, {}};
  r.slots.resize(sim.pairs().size(), true);
  if constexpr (Packs)
    compute_pair_forces<Rolling>(s.contact_law, sim.pairs(), pc, s.particles, dt, r.spring, r.slots);
  else
    compute_pair_forces_one_by_one<Rolling>(s.contact_law, sim.pairs(), pc, s.particles, dt, r.spring, r.slots);
  return r;
}
template <bool Rolling>
void check_pair_packs_equal_one_by_one(const Simulation& sim, const std::vector<Vec3>& spring, double dt) {
  const PairPass a = pair_pass<true, Rolling>(sim, spring, dt);
  const PairPass b = pair_pass<false, Rolling>(sim, spring, dt);
  CHECK(same_bits(a.spring, b.spring));
  CHECK(same_bits(a.slots.force, b.slots.force));
  CHECK(same_bits(a.slots.moment_first, b.slots.moment_first));
  CHECK(same_bits(a.slots.moment_second, b.slots.moment_second));
  CHECK(same_bits(a.slots.stiffness, b.slots.stiffness));
}
}  // namespace

namespace {
// Unbonded spheres on a grid 318 um apart (contact at 305 um, Verlet cutoff 328 um): the upper layers are
// candidates that do not touch, the lower three jittered so that about half of their pairs touch.
Simulation touching_block() {
  Scene s = test::bonded_block(8, 8, 6, 5, 0.0);
  s.bonds = Bonds{};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-25e-6, 25e-6);
  for (Vec3& x : s.particles.position) {
    const bool lower = x.z() < 2.5 * 370e-6;
    x *= 318.0 / 370.0;
    if (lower) x += Vec3(u(rng), u(rng), u(rng));
  }
  s.effects.wall_contacts = false;
  s.solver.contact_gap_ratio = 0.0;  // the candidates that do not touch stay in the list
  test::shake(s, 0.5, 2000.0, 9);
  return Simulation(std::move(s));
}
}  // namespace

TEST_CASE("the contact loop over packs of pairs equals the one-pair-at-a-time loop bit for bit", "[determinism]") {
  // Touching and free candidates, spinning particles, a pair count that leaves a partly filled last pack. The
  // springs are set so that every branch of the law runs: sticking (small), sliding (large), zero history, and
  // one at an angle to the tangent plane.
  const Simulation sim = touching_block();
  const std::size_t n = sim.pairs().size();
  REQUIRE(n % simd::kLanes != 0);
  std::size_t touching = 0, free_blocks = 0, mixed_blocks = 0;
  for (std::size_t k0 = 0; k0 < n; k0 += simd::kLanes) {
    std::size_t t = 0, m = std::min<std::size_t>(simd::kLanes, n - k0);
    for (std::size_t k = k0; k < k0 + m; ++k) t += sim.pair_slots().stiffness[k] > 0.0;
    touching += t, free_blocks += t == 0, mixed_blocks += t > 0 && t < m;
  }
  REQUIRE(touching > 10 * simd::kLanes);
  REQUIRE(free_blocks > 0);  // blocks without any touching pair, and mixed blocks, both occur
  REQUIRE(mixed_blocks > 0);
  std::vector<Vec3> spring(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double scale = k % 4 == 0 ? 0.0 : k % 4 == 1 ? 1e-9 : k % 4 == 2 ? 1e-5 : 1e-7;
    spring[k] = scale * Vec3(std::sin(0.7 * double(k)), std::cos(1.3 * double(k)), 0.5);
  }
  const double dt = sim.time_step();
  SECTION("one step, with rolling resistance") { check_pair_packs_equal_one_by_one<true>(sim, spring, dt); }
  SECTION("one step, without") { check_pair_packs_equal_one_by_one<false>(sim, spring, dt); }
  SECTION("dt = 0 (state evaluation)") { check_pair_packs_equal_one_by_one<true>(sim, spring, 0.0); }
  // The case has sliding and sticking contacts (else the selections of the law were not all exercised).
  const PairPass a = pair_pass<false, true>(sim, spring, dt);
  std::size_t sliding = 0, sticking = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (a.slots.stiffness[k] <= 0.0) continue;
    const auto& x = sim.particles().position;
    const Vec3 normal = (x[sim.pairs().second[k]] - x[sim.pairs().first[k]]).normalized();
    const Vec3 f = a.slots.force[k];
    const double fn = f.dot(normal), ft = (f - fn * normal).norm();
    (ft >= 0.999999 * sim.scene().contact_law.sliding_friction * fn ? sliding : sticking) += 1;
  }
  CHECK(sliding > 0);
  CHECK(sticking > 0);
}
