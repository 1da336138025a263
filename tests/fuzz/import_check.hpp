#pragma once
// What the importers promise (specimen/specimen_import.hpp), shared by the CSV and the LAMMPS harness: a refusal
// names one of the files read, and a specimen built from a packing holds exactly its particles in ascending id
// order, with finite positions, finite positive radii and masses, no pair overlapping by more than the tolerance,
// bonds sorted without duplicates between particles that exist, of finite positive length and radius.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include "specimen/specimen_import.hpp"
#include "tests/fuzz/specimen_check.hpp"

namespace aerobpm::fuzz {

// Runs f; a refusal must name one of the files (the first `files` entries are the paths read).
template <class F>
void refused_naming(const std::vector<std::string>& files, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    check(std::any_of(files.begin(), files.end(), [&](const std::string& p) { return what.find(p) != what.npos; }),
          "a refusal does not name the file");
  }
}

inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

inline void check_import(const ImportedPacking& in, const ImportResult& r, const ImportOptions& o) {
  const Specimen& s = r.specimen;
  check_specimen(s);
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  check(n == in.id.size(), "the specimen holds another number of particles than the file");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in.id[a] < in.id[b]; });
  for (std::size_t k = 0; k < n; ++k) {
    check(k == 0 || in.id[order[k - 1]] < in.id[order[k]], "a duplicate particle id was accepted");
    check(p.position[k] == in.position[order[k]] && p.radius[k] == in.radius[order[k]],
          "the particles are not the file's in ascending id order");
    check(p.position[k].allFinite(), "a position is not finite");
    check(finite_positive(p.radius[k]) && finite_positive(p.mass[k]) && finite_positive(p.inertia[k]),
          "a radius, mass or inertia is not finite and positive");
  }
  // All pairs (the inputs are small): the importer's cell grid must not miss an overlap.
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
      const double relative = overlap / std::min(p.radius[i], p.radius[j]);
      check(!std::isnan(relative), "the overlap of two accepted particles is not a number");
      check(relative <= o.overlap_tolerance, "two particles overlap by more than the tolerance");
      worst = std::max(worst, relative);
    }
  check(s.stats.max_residual_overlap == worst, "the recorded largest overlap is another");
  const Bonds& b = s.bonds;
  if (!o.bonds_by_distance) check(b.size() == in.bond_a.size(), "the specimen holds other bonds than the file");
  for (std::size_t k = 0; k < b.size(); ++k) {
    check(k == 0 || b.first[k - 1] < b.first[k] || (b.first[k - 1] == b.first[k] && b.second[k - 1] < b.second[k]),
          "the bonds are not sorted, or one is there twice");
    check(finite_positive(b.length0[k]) && finite_positive(b.radius[k]),
          "a bond's length or radius is not finite and positive");
  }
  check(s.spec.particle_count == n && std::isfinite(s.spec.particle_radius), "the spec does not describe the packing");
  // The smallest gap is infinite when no two particles are within a diameter of each other.
  check(std::isfinite(s.stats.packing_fraction_final) && std::isfinite(s.stats.bond_length_mean) &&
            !std::isnan(s.stats.min_gap),
        "a statistic is not a finite number");
}

// Builds the specimen from a packing read (bonds by the config's distance when it holds none) and checks it.
inline void check_build(const ImportedPacking& in, const GeneratorSpec& config, ImportOptions o) {
  o.bonds_by_distance = in.bond_a.empty();
  check(in.position.size() == in.id.size() && in.radius.size() == in.id.size() && in.line.size() == in.id.size() &&
            in.bond_b.size() == in.bond_a.size() && in.bond_radius.size() == in.bond_a.size() &&
            in.bond_length0.size() == in.bond_a.size() && in.bond_line.size() == in.bond_a.size(),
        "the packing's columns have different lengths");
  check_import(in, build_imported_specimen(in, config, "", o), o);
}

}  // namespace aerobpm::fuzz
