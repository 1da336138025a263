#include "specimen/specimen_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace aerobpm {

namespace {
const std::vector<std::string> kStyles = {"bpm/sphere", "hybrid bond sphere", "sphere"};

// Appends {:.17g} of value / unit (the value itself when the unit is 1, so that nothing rounds).
void put(std::string& out, double value, double unit) {
  fmt::format_to(std::back_inserter(out), "{:.17g}", unit == 1.0 ? value : value / unit);
}

std::string unit_note(const ExportOptions& o) {
  return o.length_unit == 1.0 ? std::string("lengths in m") : fmt::format("lengths in units of {:.17g} m", o.length_unit);
}
}  // namespace

std::vector<std::string> export_atom_styles() { return kStyles; }

ExportPacking export_packing(const Specimen& s, const std::string& description) {
  ExportPacking e;
  e.description = description;
  e.position = s.particles.position;
  e.radius = s.particles.radius;
  e.bond_first = s.bonds.first;
  e.bond_second = s.bonds.second;
  e.bond_radius = s.bonds.radius;
  e.bond_length0 = s.bonds.length0;
  e.density = s.spec.material.particle_density;
  return e;
}

std::string particles_csv(const ExportPacking& p, const ExportOptions& o) {
  std::string out = fmt::format("# {}; {}\nid,x,y,z,radius\n", p.description, unit_note(o));
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "{},", i + 1);
    for (int a = 0; a < 3; ++a) put(out, p.position[i][a], o.length_unit), out += ',';
    put(out, p.radius[i], o.length_unit);
    out += '\n';
  }
  return out;
}

std::string bonds_csv(const ExportPacking& p, const ExportOptions& o) {
  const bool full = !p.bond_radius.empty() && !p.bond_length0.empty();
  std::string out = fmt::format("# {}; {}\n{}\n", p.description, unit_note(o), full ? "id1,id2,radius,length0" : "id1,id2");
  for (std::size_t q = 0; q < p.bond_first.size(); ++q) {
    fmt::format_to(std::back_inserter(out), "{},{}", p.bond_first[q] + 1, p.bond_second[q] + 1);
    if (full) {
      out += ',';
      put(out, p.bond_radius[q], o.length_unit);
      out += ',';
      put(out, p.bond_length0[q], o.length_unit);
    }
    out += '\n';
  }
  return out;
}

std::string lammps_data(const ExportPacking& p, const ExportOptions& o) {
  if (std::find(kStyles.begin(), kStyles.end(), o.atom_style) == kStyles.end())
    throw std::invalid_argument(fmt::format("atom style '{}': the exporter writes bpm/sphere, \"hybrid bond sphere\" "
                                            "or sphere",
                                            o.atom_style));
  const bool bonds = o.atom_style != "sphere";
  const std::size_t n = p.position.size(), nb = bonds ? p.bond_first.size() : 0;
  std::string out = fmt::format("LAMMPS data file: {}; {}; atom style {}\n\n", p.description, unit_note(o), o.atom_style);
  fmt::format_to(std::back_inserter(out), "{} atoms\n1 atom types\n", n);
  if (bonds) fmt::format_to(std::back_inserter(out), "{} bonds\n1 bond types\n", nb);
  out += '\n';
  // Box: the spheres' extent and a margin of one largest diameter.
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity()), hi.fill(-std::numeric_limits<double>::infinity());
  double d_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    d_max = std::max(d_max, 2.0 * p.radius[i]);
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], p.position[i][a] - p.radius[i]), hi[a] = std::max(hi[a], p.position[i][a] + p.radius[i]);
  }
  if (n == 0) lo.fill(-1.0), hi.fill(1.0), d_max = 0.0;
  const std::array<const char*, 3> axis{"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    put(out, lo[a] - d_max, o.length_unit);
    out += ' ';
    put(out, hi[a] + d_max, o.length_unit);
    fmt::format_to(std::back_inserter(out), " {}lo {}hi\n", axis[a], axis[a]);
  }
  fmt::format_to(std::back_inserter(out), "\nAtoms # {}\n\n", o.atom_style);
  for (std::size_t i = 0; i < n; ++i) {
    const auto xyz = [&] {
      for (int a = 0; a < 3; ++a) out += ' ', put(out, p.position[i][a], o.length_unit);
    };
    const auto diameter_density = [&] {
      out += ' ', put(out, 2.0 * p.radius[i], o.length_unit);
      out += ' ', put(out, p.density, o.density_unit);
    };
    if (o.atom_style == "bpm/sphere") fmt::format_to(std::back_inserter(out), "{} 1 1", i + 1), diameter_density(), xyz();
    else if (o.atom_style == "sphere") fmt::format_to(std::back_inserter(out), "{} 1", i + 1), diameter_density(), xyz();
    else fmt::format_to(std::back_inserter(out), "{} 1", i + 1), xyz(), out += " 1", diameter_density();
    out += '\n';
  }
  if (nb > 0) {
    out += "\nBonds\n\n";
    for (std::size_t q = 0; q < nb; ++q)
      fmt::format_to(std::back_inserter(out), "{} 1 {} {}\n", q + 1, p.bond_first[q] + 1, p.bond_second[q] + 1);
  }
  return out;
}

}  // namespace aerobpm
