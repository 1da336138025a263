#pragma once
// Specimens in HDF5, with an XDMF file beside them for ParaView. Layout (format "aerobpm-specimen", version 1):
//   /                 attributes format, format_version, aerobpm_version, seed
//   /config           the TOML text the specimen was generated from (string)
//   /generator        attributes: every GeneratorSpec field, SI units in the names
//   /stats            attributes: every SpecimenStats field
//   /particles/...    position, velocity, angular_velocity (N x 3), radius, mass, inertia, youngs_modulus,
//                     poisson (N), prescribed (N, uint8), vertex_index (N, uint32 0..N-1, for the XDMF only)
//   /bonds/...        particles (B x 2 uint32: first, second), length0, radius, youngs_modulus, poisson,
//                     max_compression, torsion_moment (B), status (B, uint8), tangential_force,
//                     bending_moment (B x 3)
//   /provenance       imported specimens only: attributes format, config_path, atom_style, length_unit_m,
//                     density_unit_kg_m3, overlap_tolerance, bonds_by_distance, sources, and per source k
//                     source_<k>_role, source_<k>_path, source_<k>_sha256
// Forces and moments of the particles are not stored: they are recomputed by the first step of a run.
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "io/xdmf.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// Writes path (HDF5) and path_beside(path) (XDMF) as one set (io/atomic_file.hpp): both replaced, or neither.
void save_specimen(const std::string& path, const Specimen& specimen);

// Throws if the folder of path does not exist, path is a folder, or path is "-" (to check before a long
// generation). `what` names the output in the message.
void check_writable_folder(const std::string& path, const std::string& what = "the specimen");

// Reads and validates a specimen file. Errors name the file and the dataset or attribute that is missing or
// inconsistent (shapes, counts, particle indices, bond status values).
Specimen load_specimen(const std::string& path);

// Building blocks, reusable for other outputs (e.g. the final state of an experiment).
void write_particles(h5::File& file, const Particles& p, const std::string& group = "/particles");
void write_bonds(h5::File& file, const Bonds& b, const std::string& group = "/bonds");
Particles read_particles(const h5::File& file, const std::string& group = "/particles");
Bonds read_bonds(const h5::File& file, std::size_t particle_count, const std::string& group = "/bonds");
// Grids "particles" and "bonds" showing what write_particles / write_bonds stored.
std::vector<xdmf::Grid> xdmf_grids(std::size_t particles, std::size_t bonds,
                                   const std::string& particle_group = "/particles",
                                   const std::string& bond_group = "/bonds");

}  // namespace aerobpm
