// The Verlet list against a brute-force pair search, on its own and inside a running simulation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "kernel/cell_grid.hpp"
#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
Scene random_gas(std::size_t n, double box, std::uint64_t seed, double speed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box), rr(100e-6, 200e-6), uv(-1.0, 1.0);
  Scene s;
  while (s.particles.size() < n) {  // random sequential addition: no overlaps at the start
    const Vec3 x(u(rng), u(rng), u(rng));
    const double r = rr(rng);
    bool free = true;
    for (std::size_t j = 0; j < s.particles.size() && free; ++j)
      free = (s.particles.position[j] - x).norm() > r + s.particles.radius[j];
    if (!free) continue;
    s.particles.add(x, r, 147.0, 100e6, 0.2);
    s.particles.velocity.back() = speed * Vec3(uv(rng), uv(rng), uv(rng));
  }
  s.effects.wall_contacts = false;
  return s;
}

// The transposed incidence lists every pair once under its second particle.
void check_transpose(const PairList& list, std::size_t n) {
  std::size_t seen = 0;
  for (std::uint32_t p = 0; p < n; ++p)
    for (auto e = list.by_second_start[p]; e < list.by_second_start[p + 1]; ++e, ++seen)
      REQUIRE(list.second[list.by_second[e]] == p);
  CHECK(seen == list.size());
}

// Every pair touching now is among the pairs the simulation computes.
void check_touching_listed(const Simulation& sim) {
  const auto& x = sim.particles().position;
  const auto& r = sim.particles().radius;
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::size_t q = 0; q < sim.pairs().size(); ++q) listed.insert({sim.pairs().first[q], sim.pairs().second[q]});
  for (const auto& pr : brute_force_pairs(x, r, 0.0)) REQUIRE(listed.count(pr) == 1);
}

Scene colliding_gas() {
  Scene s = random_gas(800, 4e-3, 5, 0.2);
  s.contact_law = ContactLaw{.sliding_friction = 0.3, .rolling_friction = 0.05, .restitution = 0.9};
  return s;
}
}  // namespace

TEST_CASE("Verlet pair list equals a brute-force search on random packings", "[neighbors]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene s = random_gas(1500, 6e-3, seed, 0.0);
    const auto& x = s.particles.position;
    const auto& r = s.particles.radius;
    for (double skin : {0.0, 20e-6, 150e-6}) {
      CellGrid grid;
      PairList list;
      build_pair_list(x, r, skin, grid, list);
      const auto brute = brute_force_pairs(x, r, skin);
      REQUIRE(list.size() == brute.size());
      for (std::size_t k = 0; k < brute.size(); ++k) {
        REQUIRE(list.first[k] == brute[k].first);
        REQUIRE(list.second[k] == brute[k].second);
      }
      check_transpose(list, x.size());
    }
  }
}

// A box 2 * 10^18 cells wide per axis, more than an int counts: the cells grow to the default limit (64 cells for a
// few points) and the near pair is still found.
TEST_CASE("a cell grid over a box far wider than its cells grows its cells and finds the near pairs", "[neighbors]") {
  const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(5e-13, 0, 0), Vec3(1e6, 1e6, 1e6), Vec3(-1e6, -1e6, -1e6)};
  CellGrid grid;
  grid.build(x, 1e-12);
  CHECK(grid.cell_size() > 2e6 / 4.0);  // at most 4 cells per axis over the 2e6 m of each axis
  std::vector<std::uint32_t> near;
  grid.for_each_near(x[0], [&](std::uint32_t j) { near.push_back(j); });
  CHECK(std::count(near.begin(), near.end(), 1u) == 1);
  const std::vector<Vec3> beyond{Vec3(-1e308, 0, 0), Vec3(1e308, 0, 0)};  // a span of 2e308 is not a double
  CHECK_THROWS_WITH(grid.build(beyond, 1.0), Catch::Contains("span more than the largest double"));
}

TEST_CASE("the contact list is the part of the Verlet list within its gap", "[neighbors]") {
  for (std::uint64_t seed : {1u, 2u}) {
    const Scene s = random_gas(1500, 6e-3, seed, 0.0);
    const auto& x = s.particles.position;
    const auto& r = s.particles.radius;
    CellGrid grid;
    PairList verlet;
    build_pair_list(x, r, 150e-6, grid, verlet);
    for (double gap : {0.0, 20e-6, 100e-6}) {
      PairList list;
      std::vector<std::uint32_t> from;
      filter_pair_list(verlet, x, r, gap, list, from);
      const auto brute = brute_force_pairs(x, r, gap);
      REQUIRE(list.size() == brute.size());
      REQUIRE(list.size() < verlet.size());
      for (std::size_t k = 0; k < brute.size(); ++k) {
        REQUIRE(list.first[k] == brute[k].first);
        REQUIRE(list.second[k] == brute[k].second);
        REQUIRE(verlet.first[from[k]] == list.first[k]);
        REQUIRE(verlet.second[from[k]] == list.second[k]);
      }
      for (std::uint32_t i = 0; i < x.size(); ++i)
        for (auto k = list.start[i]; k < list.start[i + 1]; ++k) REQUIRE(list.first[k] == i);
      check_transpose(list, x.size());
    }
  }
}

TEST_CASE("during a run every touching pair is in the Verlet list, also after moves far beyond the skin",
          "[neighbors]") {
  Scene s = colliding_gas();
  s.solver.contact_gap_ratio = 0.0;  // the contact loop on the Verlet list itself
  Simulation sim(s);
  const Vec3 start = sim.particles().position[0];
  const double skin = s.solver.skin_ratio * 100e-6;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    if (k % 50 == 0) check_touching_listed(sim);
  }
  CHECK(sim.neighbor_builds() > 5);
  CHECK((sim.particles().position[0] - start).norm() > 10 * skin);
}

// The contact list is refreshed far more often than the Verlet list is rebuilt; at every step between refreshes
// it must hold every touching pair.
TEST_CASE("during a run every touching pair is in the contact list", "[neighbors]") {
  Scene s = colliding_gas();
  s.solver.contact_gap_ratio = 0.03;
  Simulation sim(s);
  std::size_t touching = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    check_touching_listed(sim);
    touching += sim.active_contacts();
  }
  CHECK(touching > 3000);  // collisions all along
  CHECK(sim.contact_list_refreshes() > 3 * sim.neighbor_builds());
  CHECK(sim.pairs().size() < sim.verlet_pairs().size());
}
