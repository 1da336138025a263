// Specimen generator (issue 3): packing, bonds, ordering, determinism, statistics, config, HDF5/XDMF.
#include <catch2/catch.hpp>
#include <hdf5.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/config.hpp"
#include "io/hdf5_file.hpp"
#include "io/xdmf.hpp"
#include "kernel/cell_grid.hpp"
#include "kernel/parallel.hpp"
#include "specimen/bonding.hpp"
#include "specimen/cylinder.hpp"
#include "specimen/generator.hpp"
#include "specimen/material.hpp"
#include "specimen/packing.hpp"
#include "specimen/spatial_order.hpp"
#include "specimen/specimen_config.hpp"
#include "specimen/specimen_io.hpp"

using namespace aerobpm;

namespace {

// A small vertical (or horizontal) specimen with the full-scale structure: 4 mm x 6 mm, ~2,300 particles.
GeneratorSpec small_spec(std::uint64_t seed = 7, bool horizontal = false) {
  GeneratorSpec s;
  s.shape = CylinderShape{.diameter = 4.0e-3, .length = 6.0e-3, .horizontal = horizontal};
  s.seed = seed;
  return s;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_particles(const Particles& a, const Particles& b) {
  return same_bits(a.radius, b.radius) && same_bits(a.mass, b.mass) && same_bits(a.inertia, b.inertia) &&
         same_bits(a.youngs_modulus, b.youngs_modulus) && same_bits(a.poisson, b.poisson) &&
         same_bits(a.prescribed, b.prescribed) && same_bits(a.position, b.position) &&
         same_bits(a.velocity, b.velocity) && same_bits(a.angular_velocity, b.angular_velocity) &&
         same_bits(a.force, b.force) && same_bits(a.moment, b.moment);
}

bool same_bonds(const Bonds& a, const Bonds& b) {
  return same_bits(a.first, b.first) && same_bits(a.second, b.second) && same_bits(a.length0, b.length0) &&
         same_bits(a.radius, b.radius) && same_bits(a.youngs_modulus, b.youngs_modulus) &&
         same_bits(a.poisson, b.poisson) && same_bits(a.status, b.status) &&
         same_bits(a.max_compression, b.max_compression) && same_bits(a.tangential_force, b.tangential_force) &&
         same_bits(a.bending_moment, b.bending_moment) && same_bits(a.torsion_moment, b.torsion_moment);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aerobpm_test_" + name)).string();
}

// Smallest centre distance over all pairs, O(N^2).
double brute_min_distance(const std::vector<Vec3>& x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) best = std::min(best, (x[i] - x[j]).norm());
  return best;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

const std::string kPresetDir = std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens";

std::string preset_path(const std::string& name) { return kPresetDir + "/" + name + ".toml"; }

// The shipped presets, split so that each slow test case stays within its CTest timeout: the full-scale ones take
// 10-100 s a seed, the coarse-grained ones together about as long as one of them.
std::vector<std::string> coarse_grained_presets() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(kPresetDir)) {
    const std::string name = e.path().stem().string();
    if (e.path().extension() == ".toml" && name != "full_scale" && name != "bending_full") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Generates seeds 1..last of a preset; returns the seeds whose packing did not converge.
std::vector<std::uint64_t> failing_seeds(const std::string& preset, std::uint64_t last) {
  GeneratorSpec spec = load_generator_spec(preset_path(preset));
  std::vector<std::uint64_t> failed;
  for (std::uint64_t seed = 1; seed <= last; ++seed) {
    spec.seed = seed;
    try {
      generate(spec);
    } catch (const std::runtime_error&) {
      failed.push_back(seed);
    }
  }
  return failed;
}

// f() run once on 1 and once on 2 OpenMP threads, small loops included (the parallel threshold set to 0).
template <class F>
auto on_1_and_2_threads(F&& f) {
  const int threads = omp_get_max_threads();
  const std::size_t threshold = kParallelThreshold;
  kParallelThreshold = 0;
  omp_set_num_threads(1);
  auto one = f();
  omp_set_num_threads(2);
  auto two = f();
  omp_set_num_threads(threads);
  kParallelThreshold = threshold;
  return std::pair{std::move(one), std::move(two)};
}

// Specimens generated once and shared by several test cases (generation is the slow part).
const Specimen& small_specimen() {
  static const Specimen s = generate(small_spec());
  return s;
}

}  // namespace

TEST_CASE("packing removes the overlaps of the inflated spheres down to the tolerance", "[specimen]") {
  PackingProblem p = packing_problem(small_spec(3));
  p.overlap_tolerance = 1e-3;
  const PackingResult r = pack_spheres(p);
  REQUIRE(r.converged);
  // The random start overlaps heavily; the packing must have done real work.
  CellGrid grid;
  const std::vector<Vec3> start = random_centres(p.container, p.wall_radius, p.count, p.seed);
  CHECK(largest_overlap(start, p.radius, grid) > 0.5 * p.radius);
  // Brute force: every pair of inflated spheres overlaps by at most the tolerance.
  const double overlap = 2.0 * p.radius - brute_min_distance(r.position);
  CHECK(overlap <= 1e-3 * p.radius);
  CHECK(overlap / p.radius == Approx(r.max_overlap).margin(1e-12));
  CHECK(r.iterations > 10);
}

TEST_CASE("after the shrink the particles have gaps and lie inside the cylinder", "[specimen]") {
  for (bool horizontal : {false, true}) {
    const Specimen s = horizontal ? generate(small_spec(11, true)) : small_specimen();
    const Particles& p = s.particles;
    REQUIRE(p.size() == particle_count(s.spec));
    // Gap between real particles: at least 2 (r_inf - r) minus the residual overlap (about 30 um here).
    const double gap = brute_min_distance(p.position) - 2.0 * s.spec.particle_radius;
    const double r_inf = s.stats.inflated_radius;
    CHECK(gap >= 2.0 * (r_inf - s.spec.particle_radius) - 1e-3 * r_inf - 1e-12);
    CHECK(gap > 20e-6);
    CHECK(s.stats.min_gap == Approx(gap).epsilon(1e-9));
    double worst = -1.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      worst = std::max(worst, protrusion(s.spec.shape, p.position[i], p.radius[i]));
    CHECK(worst <= 1e-12);
    // The outermost spheres touch the surface (the wall held the final radius), within a few micrometres.
    CHECK(worst > -5e-6);
    // Axis: z for vertical, x for horizontal.
    double extent_x = 0.0, extent_z = 0.0;
    for (const auto& x : p.position) extent_x = std::max(extent_x, x.x()), extent_z = std::max(extent_z, x.z());
    if (horizontal) CHECK(extent_x > 5.0e-3);
    else CHECK(extent_z > 5.0e-3);
  }
}

TEST_CASE("every bond: radius min(r_b, r_i, r_j), L0 = centre distance, and the list equals brute force",
          "[specimen]") {
  const Specimen& s = small_specimen();
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if ((p.position[i] - p.position[j]).norm() < s.spec.bond_distance) brute.insert({i, j});
  REQUIRE(b.size() == brute.size());
  REQUIRE(b.size() > 3 * p.size());  // about 7 bonds per particle at this size
  std::set<std::pair<std::uint32_t, std::uint32_t>> got;
  for (std::size_t k = 0; k < b.size(); ++k) {
    got.insert({b.first[k], b.second[k]});
    CHECK(b.length0[k] == (p.position[b.first[k]] - p.position[b.second[k]]).norm());
    CHECK(b.radius[k] == std::min({s.spec.bond_radius, p.radius[b.first[k]], p.radius[b.second[k]]}));
    CHECK(b.status[k] == BondStatus::intact);
  }
  CHECK(got == brute);
  // Sorted by (first, second) with first < second.
  for (std::size_t k = 0; k < b.size(); ++k) {
    CHECK(b.first[k] < b.second[k]);
    if (k) CHECK(std::make_pair(b.first[k - 1], b.second[k - 1]) < std::make_pair(b.first[k], b.second[k]));
  }
}

TEST_CASE("bond radius takes the smaller particle radius", "[specimen]") {
  Particles p;
  p.add(Vec3::Zero(), 100e-6, 100.0, 1e6, 0.2);
  p.add(Vec3(250e-6, 0, 0), 150e-6, 100.0, 1e6, 0.2);
  p.add(Vec3(0, 400e-6, 0), 150e-6, 100.0, 1e6, 0.2);
  const auto pairs = pairs_closer_than(p.position, 300e-6);
  REQUIRE(pairs.size() == 1);
  Bonds b;
  add_bonds(p, pairs, 122.5e-6, 2e6, 0.25, b);
  CHECK(b.radius[0] == 100e-6);
  CHECK(b.length0[0] == 250e-6);
  CHECK(b.youngs_modulus[0] == 2e6);
  CHECK(b.poisson[0] == 0.25);
}

TEST_CASE("same seed gives a bitwise identical specimen, and so do 1 and 2 OpenMP threads", "[specimen]") {
  const Specimen& a = small_specimen();
  const Specimen b = generate(small_spec());
  CHECK(same_particles(a.particles, b.particles));
  CHECK(same_bonds(a.bonds, b.bonds));
  // A looser packing (fewer sweeps) keeps this quick; every loop still runs on 1 and on 2 threads.
  GeneratorSpec loose = small_spec();
  loose.packing_fraction_initial = 0.55;
  const auto [one, two] = on_1_and_2_threads([&] { return generate(loose); });
  CHECK(same_particles(one.particles, two.particles));
  CHECK(same_bonds(one.bonds, two.bonds));
  CHECK(one.stats.iterations == two.stats.iterations);
  CHECK(one.stats.iterations > 20);
}

TEST_CASE("different seeds give different specimens with the same statistics", "[specimen]") {
  const Specimen& ref = small_specimen();
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const Specimen s = generate(small_spec(seed));
    CHECK_FALSE(same_bits(s.particles.position, ref.particles.position));
    CHECK(s.stats.particles == ref.stats.particles);
    CHECK(s.stats.bonds_per_particle == Approx(ref.stats.bonds_per_particle).epsilon(0.03));
    CHECK(s.stats.bond_length_mean == Approx(ref.stats.bond_length_mean).epsilon(0.01));
    CHECK(s.stats.packing_fraction_final == Approx(ref.stats.packing_fraction_final).epsilon(1e-12));
  }
}

TEST_CASE("statistics of the small specimen are consistent with its arrays", "[specimen]") {
  const Specimen& s = small_specimen();
  const SpecimenStats& t = s.stats;
  CHECK(t.particles == s.particles.size());
  CHECK(t.bonds == s.bonds.size());
  CHECK(t.bonds_per_particle == Approx(2.0 * t.bonds / t.particles));
  double sum = 0.0;
  for (double l : s.bonds.length0) sum += l;
  CHECK(t.bond_length_mean == Approx(sum / t.bonds).epsilon(1e-12));
  CHECK(t.bond_length_min >= 2.0 * t.inflated_radius * (1.0 - 1e-3));
  CHECK(t.bond_length_max < s.spec.bond_distance);
  CHECK(t.packing_fraction_initial == Approx(s.spec.packing_fraction_initial).epsilon(1e-9));
  CHECK(t.packing_fraction_final == Approx(s.spec.packing_fraction).epsilon(2e-3));  // particle count rounding
  CHECK(t.max_residual_overlap <= s.spec.overlap_tolerance);
  CHECK(t.interior_bonds_per_particle > t.bonds_per_particle);  // the surface has fewer neighbours
  CHECK(t.boundary_fraction > 0.2);
  CHECK(t.boundary_fraction < 0.8);
  CHECK(s.version == AEROBPM_VERSION);
}

TEST_CASE("structure statistics of a hand-made specimen", "[specimen]") {
  GeneratorSpec spec;
  spec.shape = CylinderShape{.diameter = 2e-3, .length = 2e-3, .horizontal = false};
  spec.bond_distance = 0.4e-3;
  Particles p;
  p.add(Vec3(0, 0, 1e-3), 0.1e-3, 100, 1e6, 0.2);
  p.add(Vec3(0.3e-3, 0, 1e-3), 0.1e-3, 100, 1e6, 0.2);
  p.add(Vec3(0, 0.35e-3, 1e-3), 0.1e-3, 100, 1e6, 0.2);
  p.add(Vec3(0, -0.7e-3, 1e-3), 0.1e-3, 100, 1e6, 0.2);  // alone, near the surface
  Bonds b;
  add_bonds(p, pairs_closer_than(p.position, spec.bond_distance), 0.05e-3, 1e6, 0.2, b);
  const SpecimenStats st = structure_stats(spec, p, b);
  CHECK(st.bonds == 2);  // 0-1 (0.3 mm), 0-2 (0.35 mm); 1-2 is 0.46 mm
  CHECK(st.unbonded_particles == 1);
  CHECK(st.bonds_per_particle == Approx(1.0));
  CHECK(st.bond_length_mean == Approx(0.325e-3));
  CHECK(st.bond_length_min == Approx(0.3e-3));
  CHECK(st.bond_length_max == Approx(0.35e-3));
  CHECK(st.min_gap == Approx(0.1e-3));
  CHECK(st.packing_fraction_final == Approx(4 * 4.0 / 3.0 * std::numbers::pi * 1e-12 / (std::numbers::pi * 2e-9)));
  // Only particle 3 (0.3 mm below the mantle) is closer to the surface than the bond distance.
  CHECK(st.boundary_fraction == Approx(0.25));
  CHECK(st.interior_bonds_per_particle == Approx(4.0 / 3.0));
}

TEST_CASE("Morton keys interleave the coordinate bits and the ordering keeps the structure", "[specimen]") {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  // Quantized coordinates (1, 0, 0) -> bit 0, (0, 1, 0) -> bit 1, (0, 0, 1) -> bit 2, (2, 0, 0) -> bit 3.
  const double q = 1.0 / 2097151.0;
  CHECK(morton_key(Vec3(1.5 * q, 0, 0), lo, hi) == 1u);
  CHECK(morton_key(Vec3(0, 1.5 * q, 0), lo, hi) == 2u);
  CHECK(morton_key(Vec3(0, 0, 1.5 * q), lo, hi) == 4u);
  CHECK(morton_key(Vec3(2.5 * q, 0, 0), lo, hi) == 8u);
  CHECK(morton_key(Vec3(1, 1, 1), lo, hi) == (std::uint64_t{1} << 63) - 1);
  // A generated specimen is in Morton order, and reordering kept every bond between the same two positions.
  const Specimen& s = small_specimen();
  const std::vector<std::uint32_t> order = morton_order(s.particles.position);
  for (std::uint32_t k = 0; k < order.size(); ++k) REQUIRE(order[k] == k);
  Particles p = s.particles;
  Bonds b = s.bonds;
  std::vector<std::uint32_t> reverse(p.size());
  for (std::uint32_t k = 0; k < p.size(); ++k) reverse[k] = static_cast<std::uint32_t>(p.size() - 1 - k);
  p.permute(reverse);
  b.remap_particles(reverse);  // reverse is its own inverse
  sort_spatially(p, b);
  CHECK(same_particles(p, s.particles));
  CHECK(same_bonds(b, s.bonds));
  // Locality: on average a bond joins particles close in memory (random order would give ~N/3).
  double span = 0.0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) span += s.bonds.second[k] - s.bonds.first[k];
  CHECK(span / s.bonds.size() < 0.1 * s.particles.size());
}

TEST_CASE("apply_material sets masses, inertia and moduli", "[specimen]") {
  Specimen s = small_specimen();
  SpecimenMaterial m;
  m.particle_density = 200.0;
  m.particle_youngs = 3e6;
  m.particle_poisson = 0.3;
  m.bond_youngs = 5e6;
  m.bond_poisson = 0.1;
  apply_material(s, m);
  const double r = s.particles.radius[10];
  const double mass = 200.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(s.particles.mass[10] == Approx(mass).epsilon(1e-14));
  CHECK(s.particles.inertia[10] == Approx(0.4 * mass * r * r).epsilon(1e-14));
  CHECK(s.particles.youngs_modulus[10] == 3e6);
  CHECK(s.particles.poisson[10] == 0.3);
  CHECK(s.bonds.youngs_modulus[5] == 5e6);
  CHECK(s.bonds.poisson[5] == 0.1);
  CHECK(s.spec.material.bond_youngs == 5e6);
  m.bond_youngs = -1.0;
  CHECK_THROWS_WITH(apply_material(s, m), Catch::Contains("bond_youngs = -1"));
  // The generator's own material: mass from the default density.
  const Specimen& g = small_specimen();
  const double rg = g.particles.radius[0];
  CHECK(g.particles.mass[0] == Approx(147.0 * 4.0 / 3.0 * std::numbers::pi * rg * rg * rg).epsilon(1e-14));
}

TEST_CASE("coarse graining: same cylinder, r = s r_full, bond radius and distance scale with r", "[specimen]") {
  const GeneratorSpec full;
  const double n_full = static_cast<double>(particle_count(full));
  CHECK(n_full == Approx(99000).epsilon(0.02));
  const GeneratorSpec c = coarse_grain(full, 1000);
  const double s = std::cbrt(n_full / 1000.0);
  CHECK(c.coarse_graining == Approx(s));
  CHECK(c.particle_radius == Approx(s * full.particle_radius));
  CHECK(c.bond_radius == Approx(s * full.bond_radius));
  CHECK(c.bond_distance == Approx(s * full.bond_distance));
  CHECK(c.shape.radius() == full.shape.radius());
  CHECK(c.shape.length == full.shape.length);
  CHECK(static_cast<double>(particle_count(c)) == Approx(1000).margin(1));
  // Inflation ratio (and so the relative gap) is the same up to the enlarged-cylinder correction.
  CHECK(inflated_radius(c) / c.particle_radius == Approx(inflated_radius(full) / full.particle_radius).epsilon(0.01));
}

TEST_CASE("config: defaults equal GeneratorSpec{}, keys in their units, unknown keys refused", "[specimen]") {
  const GeneratorSpec d = parse_generator_spec("", "empty.toml");
  const GeneratorSpec ref;
  CHECK(d.shape.radius() == Approx(ref.shape.radius()).epsilon(1e-15));  // 0.5 * 12.2 mm, rounding aside
  CHECK(d.shape.length == Approx(ref.shape.length).epsilon(1e-15));
  CHECK(d.particle_radius == ref.particle_radius);
  CHECK(d.bond_radius == ref.bond_radius);
  CHECK(d.bond_distance == Approx(ref.bond_distance).epsilon(1e-15));
  CHECK(d.packing_fraction == ref.packing_fraction);
  CHECK(d.packing_fraction_initial == ref.packing_fraction_initial);
  CHECK(d.overlap_tolerance == ref.overlap_tolerance);
  CHECK(d.max_iterations == ref.max_iterations);
  CHECK(d.relaxation == ref.relaxation);
  CHECK(d.momentum == ref.momentum);
  CHECK(d.seed == ref.seed);
  CHECK(d.material.particle_density == ref.material.particle_density);
  CHECK(d.material.bond_youngs == ref.material.bond_youngs);

  const GeneratorSpec s = parse_generator_spec(R"(
seed = 42
[cylinder]
diameter_mm = 15.87
length_mm = 40
orientation = "horizontal"
[particles]
radius_um = 150
[bonds]
distance_um = 360
[material]
bond_youngs_modulus_MPa = 2.5
)",
                                               "t.toml");
  CHECK(s.seed == 42);
  CHECK(s.shape.radius() == Approx(7.935e-3));
  CHECK(s.shape.length == Approx(40e-3));
  CHECK(s.shape.horizontal);
  CHECK(s.particle_radius == Approx(150e-6));
  CHECK(s.bond_distance == Approx(360e-6));
  CHECK(s.material.bond_youngs == Approx(2.5e6));

  const std::string unknown = message_of([] { parse_generator_spec("[particles]\nradius = 150\n", "u.toml"); });
  CHECK_THAT(unknown, Catch::Contains("u.toml") && Catch::Contains("[particles] radius") &&
                          Catch::Contains("unknown key"));
  const std::string top = message_of([] { parse_generator_spec("sed = 3\n", "v.toml"); });
  CHECK_THAT(top, Catch::Contains("v.toml") && Catch::Contains("sed") && Catch::Contains("unknown key"));
  const std::string orient = message_of([] { parse_generator_spec("[cylinder]\norientation = \"up\"\n", "o.toml"); });
  CHECK_THAT(orient, Catch::Contains("o.toml") && Catch::Contains("orientation") && Catch::Contains("\"vertical\""));
}

TEST_CASE("config: impossible packing fractions and too many particles are refused clearly", "[specimen]") {
  const std::string above = message_of(
      [] { parse_generator_spec("[particles]\npacking_fraction_initial = 0.8\n", "dense.toml"); });
  CHECK_THAT(above, Catch::Contains("dense.toml") && Catch::Contains("packing_fraction_initial") &&
                        Catch::Contains("0.8") && Catch::Contains("0.7405") && Catch::Contains("line 2"));
  const std::string final_phi =
      message_of([] { parse_generator_spec("[particles]\npacking_fraction = 0.75\n", "final.toml"); });
  CHECK_THAT(final_phi, Catch::Contains("final.toml") && Catch::Contains("packing_fraction") &&
                            Catch::Contains("0.75") && Catch::Contains("outside the valid range"));
  const std::string crowd =
      message_of([] { parse_generator_spec("[particles]\ncount = 200000\n", "crowd.toml"); });
  CHECK_THAT(crowd, Catch::Contains("crowd.toml") && Catch::Contains("too many particles for the volume") &&
                        Catch::Contains("200000 particles") && Catch::Contains("densest packing"));
  const std::string above_initial =
      message_of([] { parse_generator_spec("[particles]\ncount = 140000\n", "inflate.toml"); });
  CHECK_THAT(above_initial, Catch::Contains("inflate.toml") && Catch::Contains("too many particles") &&
                                Catch::Contains("packing_fraction_initial = 0.58"));
  // The same checks guard specs built in code.
  GeneratorSpec s;
  s.packing_fraction_initial = 0.7;
  CHECK_THROWS_WITH(generate(s), Catch::Contains("jam near 0.64"));
  s.packing_fraction_initial = 0.75;
  CHECK_THROWS_WITH(generate(s), Catch::Contains("impossible"));
  s = GeneratorSpec{};
  s.bond_distance = 300e-6;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("must exceed the particle diameter"));
  s = GeneratorSpec{};
  s.overlap_tolerance = 0.3;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("overlap_tolerance = 0.3"));
  const std::string both = message_of([] {
    parse_generator_spec("[particles]\ncount = 1000\n[coarse_graining]\ntarget_particles = 1000\n", "b.toml");
  });
  CHECK_THAT(both, Catch::Contains("count") && Catch::Contains("coarse_graining"));
}

TEST_CASE("every preset config loads", "[specimen]") {
  for (const char* name : {"full_scale", "cg_1k", "cg_5k", "cg_20k", "bending_full", "bending_cg_20k"}) {
    INFO(name);
    std::string text;
    const GeneratorSpec s = load_generator_spec(preset_path(name), &text);
    CHECK_FALSE(text.empty());
    CHECK(s.particle_radius > 0.0);
  }
  const GeneratorSpec full = load_generator_spec(preset_path("full_scale"));
  CHECK(full.shape.radius() == Approx(6.1e-3));
  CHECK(full.shape.length == Approx(27.8e-3));
  CHECK(full.particle_radius == Approx(152.5e-6));
  CHECK(full.bond_radius == Approx(122.5e-6));
  CHECK_FALSE(full.shape.horizontal);
  const GeneratorSpec bend = load_generator_spec(preset_path("bending_full"));
  CHECK(bend.shape.horizontal);
  CHECK(bend.shape.radius() == Approx(7.935e-3));
  CHECK(bend.shape.length == Approx(40e-3));
  CHECK(static_cast<double>(particle_count(load_generator_spec(preset_path("cg_5k")))) == Approx(5000).margin(2));
}

TEST_CASE("the key table of docs/specimen.md is the generated one", "[specimen]") {
  std::ifstream in(std::string(AEROBPM_SOURCE_DIR) + "/docs/specimen.md");
  REQUIRE(in);
  std::stringstream doc;
  doc << in.rdbuf();
  CHECK_THAT(doc.str(), Catch::Contains(describe_specimen_config()));
}

TEST_CASE("HDF5 round trip is exact and the XDMF file describes particles and bonds", "[specimen]") {
  Specimen s = small_specimen();
  s.config_text = "# config\nseed = 7\n";
  // Non-trivial law state, so the round trip of those fields is tested too.
  s.bonds.status[3] = BondStatus::collapsed;
  s.bonds.max_compression[3] = 0.2;
  s.bonds.tangential_force[4] = Vec3(1e-3, -2e-3, 0.5e-3);
  s.bonds.bending_moment[5] = Vec3(-1e-7, 3e-7, 2e-7);
  s.bonds.torsion_moment[6] = 4e-8;
  s.particles.velocity[2] = Vec3(0.1, 0.2, -0.3);
  s.particles.prescribed[1] = 1;
  const std::string path = temp_path("roundtrip.h5");
  save_specimen(path, s);
  const Specimen l = load_specimen(path);
  CHECK(same_particles(l.particles, s.particles));
  CHECK(same_bonds(l.bonds, s.bonds));
  CHECK(l.version == s.version);
  CHECK(l.config_text == s.config_text);
  CHECK(l.spec.seed == s.spec.seed);
  CHECK(l.spec.shape.radius() == s.spec.shape.radius());
  CHECK(l.spec.shape.horizontal == s.spec.shape.horizontal);
  CHECK(l.spec.bond_distance == s.spec.bond_distance);
  CHECK(l.spec.max_iterations == s.spec.max_iterations);
  CHECK(l.spec.material.particle_density == s.spec.material.particle_density);
  CHECK(l.stats.bonds == s.stats.bonds);
  CHECK(l.stats.bond_length_mean == s.stats.bond_length_mean);
  CHECK(l.stats.iterations == s.stats.iterations);
  CHECK(l.stats.min_gap == s.stats.min_gap);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp" + std::to_string(::getpid())));

  std::ifstream x(xdmf::path_beside(path));
  REQUIRE(x);
  std::stringstream xml;
  xml << x.rdbuf();
  const std::string text = xml.str();
  const std::string n = std::to_string(s.particles.size()), nb = std::to_string(s.bonds.size());
  CHECK_THAT(text, Catch::Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\""));
  CHECK_THAT(text, Catch::Contains("TopologyType=\"Polyline\" NumberOfElements=\"" + nb + "\" NodesPerElement=\"2\""));
  CHECK_THAT(text, Catch::Contains("aerobpm_test_roundtrip.h5:/particles/position"));
  CHECK_THAT(text, Catch::Contains("aerobpm_test_roundtrip.h5:/particles/vertex_index"));
  CHECK_THAT(text, Catch::Contains("Dimensions=\"" + nb + " 2\""));
  CHECK_THAT(text, Catch::Contains("Name=\"radius\"") && Catch::Contains("Center=\"Cell\""));
  std::filesystem::remove(path);
  std::filesystem::remove(xdmf::path_beside(path));
}

TEST_CASE("loading refuses missing or inconsistent data, naming file and dataset", "[specimen]") {
  const std::string path = temp_path("broken.h5");
  const Specimen& s = small_specimen();
  {
    h5::File f = h5::File::create(path);
    write_particles(f, s.particles);
    Bonds b = s.bonds;
    b.second[2] = static_cast<std::uint32_t>(s.particles.size() + 5);
    write_bonds(f, b, "/bad_index");
    b = s.bonds;
    b.status[1] = static_cast<BondStatus>(7);
    write_bonds(f, b, "/bad_status");
    b = s.bonds;
    b.length0.pop_back();
    write_bonds(f, b, "/short");
    f.write("/not_vectors/position", std::span<const double>(s.particles.radius));
    f.close();
  }
  const h5::File f = h5::File::open(path);
  CHECK_THAT(message_of([&] { read_bonds(f, s.particles.size()); }),
             Catch::Contains(path) && Catch::Contains("/bonds/particles") && Catch::Contains("missing dataset"));
  CHECK_THAT(message_of([&] { read_bonds(f, s.particles.size(), "/bad_index"); }),
             Catch::Contains(path) && Catch::Contains("/bad_index/particles") && Catch::Contains("bond 2"));
  CHECK_THAT(message_of([&] { read_bonds(f, s.particles.size(), "/bad_status"); }),
             Catch::Contains("/bad_status/status") && Catch::Contains("status 7"));
  CHECK_THAT(message_of([&] { read_bonds(f, s.particles.size(), "/short"); }),
             Catch::Contains("/short/length0") && Catch::Contains("rows, expected"));
  CHECK_THAT(message_of([&] { read_particles(f, "/not_vectors"); }),
             Catch::Contains("/not_vectors/position") && Catch::Contains("N x 3"));
  CHECK_THAT(message_of([&] { load_specimen(path); }),
             Catch::Contains(path) && Catch::Contains("not an aerobpm specimen"));
  CHECK_THAT(message_of([] { load_specimen("/nonexistent/specimen.h5"); }),
             Catch::Contains("/nonexistent/specimen.h5") && Catch::Contains("no such file"));
  CHECK(read_particles(f).size() == s.particles.size());  // the valid part reads
  std::filesystem::remove(path);
}

TEST_CASE("HDF5 helpers: shapes, kinds and attributes are checked", "[specimen][io]") {
  const std::string path = temp_path("helpers.h5");
  {
    h5::File f = h5::File::create(path);
    const std::vector<std::uint32_t> m{1, 2, 3, 4, 5, 6};
    f.write("/a/b/matrix", std::span<const std::uint32_t>(m), 3);
    f.set_attribute("/a", "pi", 3.25);
    f.set_attribute("/a/b/matrix", "unit", std::string("count"));
    f.set_attribute("/c", "big", std::uint64_t{1} << 60);
    f.write_string("/text", "");
    f.close();
  }
  const h5::File f = h5::File::open(path);
  CHECK(f.read<std::uint32_t>("/a/b/matrix", 2, 3) == std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6});
  CHECK(f.rows("/a/b/matrix") == 2);
  CHECK(f.double_attribute("/a", "pi") == 3.25);
  CHECK(f.string_attribute("/a/b/matrix", "unit") == "count");
  CHECK(f.uint_attribute("/c", "big") == std::uint64_t{1} << 60);
  CHECK(f.read_string("/text").empty());
  CHECK_THAT(message_of([&] { f.read<double>("/a/b/matrix", {}, 3); }), Catch::Contains("holds integers"));
  CHECK_THAT(message_of([&] { f.read<std::uint32_t>("/a/b/matrix", 3, 3); }),
             Catch::Contains("has 2 rows, expected 3"));
  CHECK_THAT(message_of([&] { f.double_attribute("/a", "e"); }), Catch::Contains("missing attribute e"));
  CHECK_THAT(message_of([&] { f.string_attribute("/a", "pi"); }), Catch::Contains("expected a string"));
  std::filesystem::remove(path);
}

namespace {
// The hostile files the fuzzer found (docs/fuzzing.md), rebuilt here: a three-particle specimen saved by
// save_specimen, then one object replaced through HDF5's C API, as a hand-made or foreign file might have it.
Specimen three_particles() {
  Specimen s;
  s.version = AEROBPM_VERSION;
  s.config_text = "seed = 1\n";
  const SpecimenMaterial m;
  const double r = s.spec.particle_radius;
  for (std::size_t i = 0; i < 3; ++i)
    s.particles.add(Vec3(2.0 * r * double(i), 0.0, r), r, m.particle_density, m.particle_youngs, m.particle_poisson);
  for (std::uint32_t i = 0; i + 1 < 3; ++i) s.bonds.add(i, i + 1, 2.0 * r, s.spec.bond_radius, m.bond_youngs, m.bond_poisson);
  s.stats.particles = 3;
  s.stats.bonds = s.bonds.size();
  return s;
}

// Saves the three particles at `path`, then lets `edit` change the open file.
void hostile_file(const std::string& path, const std::function<void(hid_t)>& edit) {
  save_specimen(path, three_particles());
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  edit(f);
  H5Fclose(f);
}

hid_t string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  return t;
}

// Replaces the attribute `name` of the root by an array of four values of type `type` (a string or an integer).
void replace_root_attribute(hid_t f, const char* name, hid_t type, const void* values) {
  H5Adelete(f, name);
  const hsize_t four = 4;
  const hid_t space = H5Screate_simple(1, &four, nullptr);
  const hid_t a = H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, values);
  H5Aclose(a), H5Sclose(space);
}
}  // namespace

TEST_CASE("hostile specimen files are refused, not crashed on (found by fuzzing)", "[specimen][io]") {
  const std::string dir = (std::filesystem::temp_directory_path() / ("aerobpm_hostile_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the loader reports; HDF5's own stack traces are noise here
  // A string never written reads as a null pointer, which HDF5's C++ API handed to strlen.
  hostile_file(dir + "/null_config_string.h5", [](hid_t f) {
    H5Ldelete(f, "config", H5P_DEFAULT);
    const hid_t type = string_type(), space = H5Screate(H5S_SCALAR);
    H5Dclose(H5Dcreate2(f, "config", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space), H5Tclose(type);
  });
  CHECK(load_specimen(dir + "/null_config_string.h5").config_text.empty());
  // Arrays where one value belongs: HDF5 wrote them all into the one value's memory.
  hostile_file(dir + "/array_version_attribute.h5", [](hid_t f) {
    const std::int64_t ones[4] = {1, 1, 1, 1};
    replace_root_attribute(f, "format_version", H5T_NATIVE_INT64, ones);
  });
  CHECK_THAT(message_of([&] { load_specimen(dir + "/array_version_attribute.h5"); }),
             Catch::Contains("/ attribute format_version: holds 4 values, expected one"));
  hostile_file(dir + "/array_string_attribute.h5", [](hid_t f) {
    const char* versions[4] = {"0.1.0", "0.1.0", "0.1.0", "0.1.0"};
    const hid_t type = string_type();
    replace_root_attribute(f, "aerobpm_version", type, versions);
    H5Tclose(type);
  });
  CHECK_THAT(message_of([&] { load_specimen(dir + "/array_string_attribute.h5"); }),
             Catch::Contains("/ attribute aerobpm_version: holds 4 values, expected one"));
  // 2^27 rows claimed with no data stored: refused before the 3 GB for them are allocated.
  hostile_file(dir + "/unstored_rows.h5", [](hid_t f) {
    H5Ldelete(f, "particles/position", H5P_DEFAULT);
    const hsize_t dims[2] = {hsize_t(1) << 27, 3};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    H5Dclose(H5Dcreate2(f, "particles/position", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
  });
  CHECK_THAT(message_of([&] { load_specimen(dir + "/unstored_rows.h5"); }),
             Catch::Contains("/particles/position: has 134217728 rows, but their values are not stored"));
  save_specimen(dir + "/three_particles.h5", three_particles());
  CHECK(load_specimen(dir + "/three_particles.h5").particles.size() == 3);
  std::filesystem::remove_all(dir);
}

TEST_CASE("packing that cannot converge in the allowed sweeps is reported", "[specimen]") {
  GeneratorSpec s = small_spec();
  s.max_iterations = 5;
  // 5 sweeps with the absorbing wall, then 5 with the mirroring mantle.
  CHECK_THROWS_WITH(generate(s), Catch::Contains("did not converge") && Catch::Contains("after 10 iterations"));
}

TEST_CASE("an absorbing pass that does not converge is followed by a mirroring pass, the same bits on 1 and 2 "
          "OpenMP threads",
          "[specimen]") {
  GeneratorSpec spec = small_spec();
  spec.packing_fraction_initial = 0.55;
  PackingProblem p = packing_problem(spec);
  p.max_iterations = 30;  // too few to converge: both passes run, and the first sweeps push many centres outward
  const auto [one, two] = on_1_and_2_threads([&] { return pack_spheres(p); });
  CHECK(one.passes == 2);
  CHECK(one.iterations == 60);
  CHECK_FALSE(one.converged);
  CHECK(same_bits(one.position, two.position));
  const CylinderShape domain = centre_domain(p.container, p.wall_radius);
  for (const Vec3& x : one.position) CHECK((project_into(domain, p.wall_radius, x) - x).norm() == 0.0);
}

TEST_CASE("a point outside the mantle is mirrored back inside by its overshoot", "[specimen]") {
  const CylinderShape vertical{4.0, 10.0, false}, horizontal{4.0, 10.0, true};  // radius 2
  CHECK((mirror_through_mantle(vertical, Vec3(0.0, 2.5, 3.0)) - Vec3(0.0, 1.5, 3.0)).norm() < 1e-15);
  CHECK((mirror_through_mantle(horizontal, Vec3(4.0, 0.0, -3.0)) - Vec3(4.0, 0.0, -1.0)).norm() < 1e-15);
  CHECK((mirror_through_mantle(vertical, Vec3(1.0, 1.0, 12.0)) - Vec3(1.0, 1.0, 12.0)).norm() == 0.0);
}

TEST_CASE("coarse-grained presets 1k and 5k: counts and interior coordination of full scale", "[specimen]") {
  for (const auto& [name, target] : {std::pair{"cg_1k", 1000.0}, std::pair{"cg_5k", 5000.0}}) {
    INFO(name);
    const Specimen s = generate(load_generator_spec(preset_path(name)));
    CHECK(static_cast<double>(s.stats.particles) == Approx(target).epsilon(0.02));
    // Full scale has 7.89 bonds per interior particle (docs/specimen.md).
    CHECK(s.stats.interior_bonds_per_particle == Approx(7.89).epsilon(0.03));
    CHECK(s.stats.bond_length_mean / s.spec.particle_radius == Approx(340.9 / 152.5).epsilon(0.01));
    CHECK(s.stats.unbonded_particles == 0);
  }
}

TEST_CASE("full scale reproduces Table 1 (counts) within 60 s", "[specimen][slow]") {
  const Specimen s = generate(load_generator_spec(preset_path("full_scale")));
  CHECK(static_cast<double>(s.stats.particles) == Approx(99000).epsilon(0.02));
  CHECK(static_cast<double>(s.stats.bonds) == Approx(380000).epsilon(0.03));
  // The paper's 370 um mean bond length is out of reach with a distance threshold at this number density
  // (docs/specimen.md, "Mean bond length"); this asserts what the generator does give.
  CHECK(s.stats.bond_length_mean == Approx(340.9e-6).epsilon(0.01));
  CHECK(s.stats.seconds < 60.0);
}

TEST_CASE("coarse-grained 20k presets (compression, bending)", "[specimen][slow]") {
  for (const char* name : {"cg_20k", "bending_cg_20k"}) {
    INFO(name);
    const Specimen s = generate(load_generator_spec(preset_path(name)));
    CHECK(static_cast<double>(s.stats.particles) == Approx(20000).epsilon(0.02));
    CHECK(s.stats.interior_bonds_per_particle == Approx(7.89).epsilon(0.03));
  }
}

TEST_CASE("seeds 1-20 of the 300- and 500-particle presets all generate", "[specimen]") {
  for (const char* name : {"cg_300", "cg_500"}) {
    INFO(name);
    CHECK(failing_seeds(name, 20) == std::vector<std::uint64_t>{});
  }
}

TEST_CASE("seeds 1-100 of every coarse-grained preset all generate", "[specimen][slow]") {
  const std::vector<std::string> names = coarse_grained_presets();
  CHECK(names.size() == 9);
  for (const std::string& name : names) {
    INFO(name);
    REQUIRE(load_generator_spec(preset_path(name)).coarse_graining > 1.0);  // no full-scale preset in this list
    CHECK(failing_seeds(name, 100) == std::vector<std::uint64_t>{});
  }
}

TEST_CASE("seeds 1-100 of the full-scale compression preset all generate", "[specimen][slow]") {
  CHECK(failing_seeds("full_scale", 100) == std::vector<std::uint64_t>{});
}

TEST_CASE("seeds 1-100 of the full-scale bending preset all generate", "[specimen][slow]") {
  CHECK(failing_seeds("bending_full", 100) == std::vector<std::uint64_t>{});
}
