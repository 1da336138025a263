// Bitwise reproducibility: across OpenMP thread counts, and when an effect that cannot act is switched off.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cstring>

#include "kernel/parallel.hpp"
#include "kernel/simulation.hpp"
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

TEST_CASE("switching off particle contacts where no particles touch changes no bit", "[determinism]") {
  // Bonded neighbours sit 370 um apart with radii 152.5 um: a 65 um gap that a gentle shake never closes.
  Scene on = test::bonded_block(6, 6, 6, 4, 0.02);
  test::shake(on, 0.01, 10.0, 2);
  on.effects.wall_contacts = false;
  on.solver.skin_ratio = 0.5;  // a wide skin puts the bonded neighbours into the Verlet list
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
