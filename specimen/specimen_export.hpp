#pragma once
// A packing (a specimen, or the final state of an experiment) as the CSV files and the LAMMPS data file that
// `aerobpm import` reads (docs/import_export.md), so another tool can run the same structure. Doubles are written
// with {:.17g}: with a length unit of 1 (metres) the import reads back every position, radius and bond length
// bit for bit.
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/vec3.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

struct ExportPacking {
  std::string description;  // one line: what it is and where it came from
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint32_t> bond_first, bond_second;  // particle indices (0-based)
  std::vector<double> bond_radius, bond_length0;       // per bond; empty when the source does not record them
  double density = 0.0;                                // kg/m^3 of every particle (LAMMPS)
};

// Every particle and every bond of the specimen (broken ones too: a specimen fresh from generate or import has
// none), with the density of its material.
ExportPacking export_packing(const Specimen& specimen, const std::string& description);

struct ExportOptions {
  double length_unit = 1.0;   // metres per length unit written
  double density_unit = 1.0;  // kg/m^3 per density unit written (LAMMPS)
  // "bpm/sphere" (id molecule type diameter density x y z, with Bonds), "hybrid bond sphere" (id type x y z
  // molecule diameter density, with Bonds) or "sphere" (id type diameter density x y z; that style has no bonds,
  // so the file holds none).
  std::string atom_style = "bpm/sphere";
};
// The atom styles the exporter writes.
std::vector<std::string> export_atom_styles();

// The texts: particles "id,x,y,z,radius"; bonds "id1,id2[,radius,length0]"; ids are the indices + 1. Each starts
// with a '#' line holding the description and the unit.
std::string particles_csv(const ExportPacking& packing, const ExportOptions& options);
std::string bonds_csv(const ExportPacking& packing, const ExportOptions& options);
// A LAMMPS data file: title, counts, one atom type (and one bond type), box bounds enclosing the spheres with a
// margin of one largest diameter on every side, Atoms with the style's comment, Bonds. No Masses (per-atom
// masses come from diameter and density). Throws std::invalid_argument for an unknown atom style.
std::string lammps_data(const ExportPacking& packing, const ExportOptions& options);

}  // namespace aerobpm
