#include "specimen/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "specimen/bonding.hpp"
#include "specimen/cylinder.hpp"
#include "specimen/material.hpp"
#include "specimen/packing.hpp"
#include "specimen/spatial_order.hpp"

namespace aerobpm {

namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

[[noreturn]] void refuse(const std::string& message) {
  throw std::invalid_argument("specimen generator: " + message);
}

void validate_geometry(const GeneratorSpec& s) {
  if (!(s.shape.diameter > 0.0 && s.shape.length > 0.0))
    refuse(fmt::format("the cylinder needs a positive diameter and length (got {} m, {} m)", s.shape.diameter,
                       s.shape.length));
  if (!(s.particle_radius > 0.0)) refuse(fmt::format("particle radius {} m must be > 0", s.particle_radius));
  if (!(s.bond_radius > 0.0)) refuse(fmt::format("bond radius {} m must be > 0", s.bond_radius));
  if (!(s.bond_distance > 2.0 * s.particle_radius))
    refuse(fmt::format("bond distance {:.4g} um must exceed the particle diameter {:.4g} um, or no pair could be "
                       "bonded (the shrunk particles do not touch)",
                       s.bond_distance * 1e6, 2e6 * s.particle_radius));
  if (4.0 * s.particle_radius > std::min(s.shape.diameter, s.shape.length))
    refuse(fmt::format("particles of radius {:.4g} um are too large for a cylinder of diameter {:.4g} mm and "
                       "length {:.4g} mm",
                       s.particle_radius * 1e6, 1e3 * s.shape.diameter, s.shape.length * 1e3));
}

void validate_packing_fractions(const GeneratorSpec& s) {
  const double phi0 = s.packing_fraction_initial;
  if (!(phi0 > 0.0)) refuse(fmt::format("packing_fraction_initial = {} must be > 0", phi0));
  if (phi0 > kDensestPacking)
    refuse(fmt::format("packing_fraction_initial = {} is impossible: no packing of equal spheres exceeds "
                       "pi/sqrt(18) = {}",
                       phi0, kDensestPacking));
  if (phi0 > kRandomPackingLimit)
    refuse(fmt::format("packing_fraction_initial = {} cannot be reached by random packing: equal spheres jam "
                       "near {} and the overlaps would not vanish; use at most {}",
                       phi0, kRandomPackingLimit, kRandomPackingLimit));
  if (s.particle_count == 0 && !(s.packing_fraction > 0.0))
    refuse(fmt::format("packing_fraction = {} must be > 0", s.packing_fraction));
  const double n = static_cast<double>(particle_count(s));
  const double phi = n * sphere_volume(s.particle_radius) / cylinder_volume(s.shape);
  const std::string what = fmt::format("{:.0f} particles of radius {:.4g} um fill {:.2f} % of the cylinder "
                                       "({:.4g} mm^3)",
                                       n, s.particle_radius * 1e6, 100.0 * phi, cylinder_volume(s.shape) * 1e9);
  if (phi > kDensestPacking)
    refuse(fmt::format("too many particles for the volume: {}, more than the densest packing of equal spheres "
                       "({:.2f} %)",
                       what, 100.0 * kDensestPacking));
  if (phi >= phi0)
    refuse(fmt::format("too many particles for the volume: {}; that must stay below packing_fraction_initial = "
                       "{} because the packing stage works at an inflated radius and then shrinks",
                       what, phi0));
  if (n < 2.0 || n > 4.0e9) refuse(fmt::format("{:.0f} particles: need between 2 and 4e9", n));
}

void validate_iteration(const GeneratorSpec& s) {
  const double r_inf = inflated_radius(s);
  // Overlaps of the inflated spheres up to 2 (r_inf - r) still leave the shrunk spheres apart.
  const double limit = 2.0 * (r_inf - s.particle_radius) / r_inf;
  if (!(s.overlap_tolerance > 0.0 && s.overlap_tolerance < limit))
    refuse(fmt::format("overlap_tolerance = {} must be in (0, {:.4g}): larger overlaps of the inflated spheres "
                       "(radius {:.4g} um) would survive the shrink to {:.4g} um",
                       s.overlap_tolerance, limit, r_inf * 1e6, s.particle_radius * 1e6));
  if (s.max_iterations < 1) refuse(fmt::format("max_iterations = {} must be >= 1", s.max_iterations));
  if (!(s.relaxation > 0.0 && s.relaxation <= 1.0))
    refuse(fmt::format("relaxation = {} must be in (0, 1]", s.relaxation));
  if (!(s.momentum >= 0.0 && s.momentum < 1.0)) refuse(fmt::format("momentum = {} must be in [0, 1)", s.momentum));
  if (!(s.coarse_graining > 0.0)) refuse(fmt::format("coarse graining factor {} must be > 0", s.coarse_graining));
}

Particles make_particles(const GeneratorSpec& s, const std::vector<Vec3>& x) {
  Particles p;
  p.reserve(x.size());
  const SpecimenMaterial& m = s.material;
  for (const auto& xi : x) p.add(xi, s.particle_radius, m.particle_density, m.particle_youngs, m.particle_poisson);
  return p;
}

// Smallest surface gap between any two particles (searched up to a gap of one diameter; infinity if none).
double smallest_gap(const Particles& p) {
  if (p.size() < 2) return std::numeric_limits<double>::infinity();
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& [i, j] : pairs_closer_than(p.position, 4.0 * r_max))
    gap = std::min(gap, (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j]);
  return gap;
}

void bond_length_stats(const Bonds& b, SpecimenStats& st) {
  if (b.size() == 0) return;
  double sum = 0.0, lo = b.length0[0], hi = b.length0[0];
  for (double l : b.length0) sum += l, lo = std::min(lo, l), hi = std::max(hi, l);
  st.bond_length_mean = sum / static_cast<double>(b.size());
  st.bond_length_min = lo;
  st.bond_length_max = hi;
}

}  // namespace

std::size_t particle_count(const GeneratorSpec& s) {
  if (s.particle_count > 0) return s.particle_count;
  const double n = s.packing_fraction * cylinder_volume(s.shape) / sphere_volume(s.particle_radius);
  return static_cast<std::size_t>(std::llround(std::min(n, 1e18)));
}

CylinderShape enlarged_cylinder(const GeneratorSpec& s, double r_inf) {
  const double d = r_inf - s.particle_radius;
  return CylinderShape{s.shape.diameter + 2.0 * d, s.shape.length + 2.0 * d, s.shape.horizontal};
}

double inflated_radius(const GeneratorSpec& s) {
  const double n = static_cast<double>(particle_count(s));
  // Fixed point: the enlarged volume depends only weakly on r_inf (a few per mille at full scale).
  double r = s.particle_radius;
  for (int k = 0; k < 50; ++k)
    r = std::cbrt(s.packing_fraction_initial * cylinder_volume(enlarged_cylinder(s, r)) /
                  (n * sphere_volume(1.0)));
  return r;
}

PackingProblem packing_problem(const GeneratorSpec& s) {
  PackingProblem p;
  p.container = s.shape;
  p.count = particle_count(s);
  p.radius = inflated_radius(s);
  p.wall_radius = s.particle_radius;
  p.overlap_tolerance = s.overlap_tolerance;
  p.max_iterations = s.max_iterations;
  p.relaxation = s.relaxation;
  p.momentum = s.momentum;
  p.seed = s.seed;
  return p;
}

double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  while (meminfo >> key >> kib)
    if (key == "MemAvailable:") return kib * 1024.0;
  return static_cast<double>(sysconf(_SC_AVPHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

void check_memory(const GeneratorSpec& s) {
  const double n = static_cast<double>(particle_count(s));
  const double need = n * kGeneratorBytesPerParticle, have = available_memory_bytes();
  if (need > have)
    refuse(fmt::format("{:.4g} particles need about {:.3g} GiB of memory ({:.0f} bytes each) but {:.3g} GiB are "
                       "available: coarse-grain further (fewer target_particles) or use a larger machine",
                       n, need / kGiB, kGeneratorBytesPerParticle, have / kGiB));
}

void validate(const GeneratorSpec& s) {
  validate_geometry(s);
  validate_packing_fractions(s);
  validate_iteration(s);
  validate(s.material);
}

GeneratorSpec coarse_grain_by_factor(const GeneratorSpec& full, double s) {
  if (!(s > 0.0 && std::isfinite(s))) refuse(fmt::format("coarse-graining factor {} must be > 0", s));
  GeneratorSpec c = full;
  c.particle_radius *= s;
  c.bond_radius *= s;
  c.bond_distance *= s;
  c.coarse_graining *= s;
  if (c.particle_count > 0)
    c.particle_count = static_cast<std::size_t>(std::llround(static_cast<double>(c.particle_count) / (s * s * s)));
  return c;
}

GeneratorSpec coarse_grain(const GeneratorSpec& full, double target_particles) {
  if (!(target_particles >= 2.0))
    refuse(fmt::format("coarse graining to {} particles: need at least 2", target_particles));
  const double n_full = static_cast<double>(particle_count(full));
  return coarse_grain_by_factor(full, std::cbrt(n_full / target_particles));
}

SpecimenStats structure_stats(const GeneratorSpec& spec, const Particles& p, const Bonds& b) {
  SpecimenStats st;
  st.particles = p.size();
  st.bonds = b.size();
  st.bonds_per_particle = p.size() ? 2.0 * static_cast<double>(b.size()) / static_cast<double>(p.size()) : 0.0;
  bond_length_stats(b, st);
  std::vector<std::uint32_t> degree(p.size(), 0);
  for (std::size_t k = 0; k < b.size(); ++k) ++degree[b.first[k]], ++degree[b.second[k]];
  st.unbonded_particles = static_cast<std::size_t>(std::count(degree.begin(), degree.end(), 0u));
  // Particles closer to the surface than the bond distance miss part of their neighbourhood; the interior
  // coordination is the one the coarse-graining rule keeps.
  double solid = 0.0, interior_bonds = 0.0;
  std::size_t boundary = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    solid += sphere_volume(p.radius[i]);
    if (depth_below_surface(spec.shape, p.position[i]) < spec.bond_distance) ++boundary;
    else interior_bonds += degree[i];
  }
  const std::size_t interior = p.size() - boundary;
  st.packing_fraction_final = solid / cylinder_volume(spec.shape);
  st.boundary_fraction = p.size() ? static_cast<double>(boundary) / static_cast<double>(p.size()) : 0.0;
  st.interior_bonds_per_particle = interior ? interior_bonds / static_cast<double>(interior) : 0.0;
  st.min_gap = smallest_gap(p);
  return st;
}

Specimen generate(const GeneratorSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(spec);
  check_memory(spec);
  const PackingProblem problem = packing_problem(spec);
  PackingResult packed = pack_spheres(problem);
  if (!packed.converged)
    throw std::runtime_error(fmt::format(
        "specimen generator: the packing did not converge: the largest overlap is still {:.3g} of the inflated "
        "radius after {} iterations ({} with an absorbing wall, then as many with a mirroring mantle; tolerance "
        "{:.3g}); raise max_iterations or lower packing_fraction_initial",
        packed.max_overlap, packed.iterations, spec.max_iterations, spec.overlap_tolerance));
  Specimen s;
  s.spec = spec;
  s.version = AEROBPM_VERSION;
  // The shrink: the packed centres get the final radius.
  s.particles = make_particles(spec, packed.position);
  add_bonds(s.particles, pairs_closer_than(s.particles.position, spec.bond_distance), spec.bond_radius,
            spec.material.bond_youngs, spec.material.bond_poisson, s.bonds);
  sort_spatially(s.particles, s.bonds);
  s.stats = structure_stats(spec, s.particles, s.bonds);
  s.stats.inflated_radius = problem.radius;
  s.stats.packing_fraction_initial = static_cast<double>(problem.count) * sphere_volume(problem.radius) /
                                     cylinder_volume(enlarged_cylinder(spec, problem.radius));
  s.stats.max_residual_overlap = packed.max_overlap;
  s.stats.iterations = packed.iterations;
  s.stats.shakes = packed.shakes;
  s.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string format_stats(const Specimen& s) {
  const SpecimenStats& t = s.stats;
  std::string out;
  out += fmt::format("particles              {}  (radius {:.2f} um, coarse graining s = {:.4g})\n", t.particles,
                     s.spec.particle_radius * 1e6, s.spec.coarse_graining);
  out += fmt::format("bonds                  {}  ({:.3f} bonds per particle, {} particles without a bond)\n",
                     t.bonds, t.bonds_per_particle, t.unbonded_particles);
  out += fmt::format("bond length            mean {:.1f} um, min {:.1f} um, max {:.1f} um\n",
                     t.bond_length_mean * 1e6, t.bond_length_min * 1e6, t.bond_length_max * 1e6);
  out += fmt::format("packing fraction       {:.4f} before the shrink (radius {:.2f} um), {:.4f} after\n",
                     t.packing_fraction_initial, t.inflated_radius * 1e6, t.packing_fraction_final);
  // A first pass that converges stops within max_iterations, so more sweeps mean the mirroring pass ran.
  const bool mirrored = t.iterations > s.spec.max_iterations;
  out += fmt::format("residual overlap       {:.3g} of the inflated radius after {} iterations ({} shakes{})\n",
                     t.max_residual_overlap, t.iterations, t.shakes,
                     mirrored ? "; the absorbing wall jammed, converged with a mirroring mantle" : "");
  out += fmt::format("smallest gap           {:.2f} um between final particles\n", t.min_gap * 1e6);
  out += fmt::format("near the surface       {:.1f} % of the particles (closer than the bond distance); "
                     "{:.3f} bonds per particle in the interior\n",
                     100.0 * t.boundary_fraction, t.interior_bonds_per_particle);
  out += fmt::format("time                   {:.2f} s (seed {})", t.seconds, s.spec.seed);
  return out;
}

}  // namespace aerobpm
