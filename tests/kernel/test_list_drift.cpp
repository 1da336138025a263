// When the neighbour lists are rebuilt (kernel/list_drift.hpp): the affine test against brute force where it is
// tight, the fit, and a squeezed block.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "kernel/list_drift.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
// Every pair touching in x is among `listed`.
bool all_listed(const std::vector<Vec3>& x, const std::vector<double>& r,
                const std::set<std::pair<std::uint32_t, std::uint32_t>>& listed) {
  for (const auto& pr : brute_force_pairs(x, r, 0.0))
    if (!listed.count(pr)) return false;
  return true;
}

// The case where the test is tight: 6 x 6 x 7 spheres of radius r, layers 2 r + margin + 1 nm apart in z (so no
// pair is listed) and 400 um apart in x and y. The motion: a squeeze eps along z (A = diag(0, 0, -eps)), and layers
// moving by +e, -e, +e, ... in z on top of it (no affine part: over seven layers the zig-zag has no slope), so
// each layer closes on the next by 2 e.
struct Layers {
  static constexpr double r = 150e-6, margin = 25e-6, dz = 2 * r + margin + 1e-9;
  std::vector<Vec3> x0;
  std::vector<double> radius;
  Layers() {
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) x0.emplace_back(i * 400e-6, j * 400e-6, k * dz), radius.push_back(r);
  }
  std::vector<Vec3> moved(double eps, double e) const {
    std::vector<Vec3> x = x0;
    for (auto& p : x) {
      const int layer = static_cast<int>(std::lround(p.z() / dz));
      p.z() += -eps * p.z() + (layer % 2 == 0 ? e : -e);
    }
    return x;
  }
  // Whether the list built on x0 is kept for the motion (eps, e), by the test of list_drift.hpp.
  bool kept(double eps, double e) const {
    const std::vector<Vec3> x = moved(eps, e);
    ListDrift drift;
    drift.reset(x0);
    drift.fit(x);
    double moved2 = 0.0, residual2 = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      moved2 = std::max(moved2, drift.displacement2(i, x[i])),
      residual2 = std::max(residual2, drift.residual2(i, x[i]));
    return drift.holds(moved2, residual2, margin, r);
  }
};
}  // namespace

// Squeezes and zig-zags on both sides of the bound: whenever the test keeps the list, no left-out pair touches;
// next to where they start to touch (eps > margin / (2 r + margin) = 7.7 %, or 2 e > margin) it still keeps it.
// A bound looser by a factor of two in either term keeps lists with touching pairs here and fails the test.
TEST_CASE("a list the affine drift test keeps holds every touching pair", "[neighbors]") {
  const Layers s;
  const std::set<std::pair<std::uint32_t, std::uint32_t>> none;
  int kept = 0, touching = 0;
  for (int ie = 0; ie <= 12; ++ie)
    for (int ieps = 0; ieps <= 12; ++ieps) {
      const double e = ie * 2e-6, eps = ieps * 0.01;
      const bool touch = !all_listed(s.moved(eps, e), s.radius, none);
      touching += touch;
      if (!s.kept(eps, e)) continue;
      ++kept;
      REQUIRE_FALSE(touch);
    }
  CHECK(touching > 60);
  CHECK(kept > 20);
  CHECK(s.kept(0.07, 0.0));     // touching from 7.7 %
  CHECK(s.kept(0.0, 10e-6));    // touching from 12.5 um, where the plain test holds too
  CHECK(s.kept(0.01, 8e-6));    // 2 x 8/7 x 8 + 1 % x 325 = 21.5 of the 25 um (the fit leaves e/7 in b)
  CHECK_FALSE(s.kept(0.08, 0.0));
}

// An exact affine motion leaves no residual, whatever its size; a sample that spans only a plane still fits.
TEST_CASE("the affine fit recovers an affine motion", "[neighbors]") {
  const std::vector<Vec3> x0 = Layers().x0;
  const std::vector<Vec3> flat = [&] {
    std::vector<Vec3> f = x0;
    for (auto& p : f) p.z() = 0.0;
    return f;
  }();
  Eigen::Matrix3d a;
  a << 0.01, 0.002, 0, -0.003, 0.004, 0.001, 0, 0.002, -0.2;
  for (const std::vector<Vec3>* ref : {&x0, &flat}) {
    std::vector<Vec3> x = *ref;
    for (auto& p : x) p += a * p + Vec3(1e-3, -2e-3, 5e-4);
    ListDrift drift;
    drift.reset(*ref);
    drift.fit(x);
    double residual2 = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) residual2 = std::max(residual2, drift.residual2(i, x[i]));
    CHECK(std::sqrt(residual2) < 1e-12);
  }
}

// A bonded block squeezed between its layers, every touching pair listed at every step. Elastic, it deforms
// nearly affinely, and the Verlet list is rebuilt only every few per cent of strain (the stretch of the closest
// left-out pairs, |A| (2 r + skin), uses up the skin), instead of at each half skin of the top layer's travel as the
// plain test would. With the paper's law the bonds collapse layer by layer, the motion is far from affine, and
// the gain is smaller, never a loss (the plain test is part of the test).
TEST_CASE("a squeezed block rebuilds its Verlet list seldom and lists every touching pair", "[neighbors]") {
  for (const bool elastic : {true, false}) {
    Scene s = test::bonded_block(4, 4, 4, 9);
    if (elastic) s.bond_law = LinearElasticLaw{};
    s.effects.wall_contacts = false;
    s.solver.contact_gap_ratio = 0.0;  // the contact loop on the Verlet list itself
    const double speed = 1.0;
    test::squeeze_between_layers(s, speed);
    Simulation sim(s);
    const double skin = s.solver.skin_ratio * 152.5e-6;
    const double travel = 0.2 * 3 * 370e-6;  // 20 % of the height
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    while (sim.time() * speed < travel) {
      sim.step();
      listed.clear();
      for (std::size_t q = 0; q < sim.pairs().size(); ++q)
        listed.insert({sim.pairs().first[q], sim.pairs().second[q]});
      REQUIRE(all_listed(sim.particles().position, sim.particles().radius, listed));
    }
    const double plain = std::floor(travel / (0.5 * skin));  // rebuilds the plain test needs at least
    const double rebuilds = double(sim.neighbor_builds() - 1);  // the first build is the constructor's
    REQUIRE(plain >= 19);
    if (elastic) {
      // Each rebuild lasts ~(skin - 2 |e|) / (2 r + skin) ~ 4.5 % of strain: ~4 rebuilds.
      CHECK(rebuilds <= plain / 3.0);
    } else {
      CHECK(sim.count_bonds(BondStatus::collapsed) > 20);
      CHECK(sim.active_contacts() > 0);
      CHECK(rebuilds <= plain);
    }
  }
}
