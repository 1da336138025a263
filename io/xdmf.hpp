#pragma once
// XDMF (version 3) descriptions of HDF5 data, so ParaView (File > Open, "Xdmf3 Reader") shows particles as points
// with their radius and other fields, and bonds as two-node lines with per-bond fields. The XDMF file holds no
// data, only paths into the .h5 beside it. General on purpose: the specimen uses it now, the final state of an
// experiment (positions, bond status, residual bond strain) later.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace aerobpm {
class OutputSet;
}

namespace aerobpm::xdmf {

enum class Number { float64, uint32, uint8 };

struct Field {
  std::string name;             // as shown in ParaView
  std::string dataset;          // absolute path in the .h5, e.g. "/particles/radius"
  std::size_t components = 1;   // 1 (scalar) or 3 (vector, N x 3)
  Number type = Number::float64;
};

enum class Topology {
  points,  // Polyvertex: one vertex cell per point; fields per point
  lines,   // Polyline with 2 nodes per element; fields per line (cell)
};

struct Grid {
  std::string name;
  Topology topology = Topology::points;
  std::size_t points = 0;        // rows of the geometry dataset
  std::string geometry;          // N x 3 float64 positions
  std::size_t lines = 0;         // lines only: rows of the connectivity dataset
  // points: N uint32 dataset 0, 1, ..., N-1 (ParaView makes no vertex cells, so draws nothing, without it);
  // lines: lines x 2 uint32 point indices (0-based).
  std::string connectivity;
  std::vector<Field> fields;
};

// The XDMF text for grids stored in the file h5_name (written as given: use a name relative to the XDMF file).
std::string render(const std::string& h5_name, std::span<const Grid> grids);

// Writes render() to xdmf_path atomically (temporary file, then rename). h5_name is stored relative, so the pair
// can be moved together.
void write(const std::string& xdmf_path, const std::string& h5_name, std::span<const Grid> grids);

// The same into a set of outputs (atomic_file.hpp), written with the .h5 it refers to.
void write(OutputSet& set, const std::string& xdmf_path, const std::string& h5_name, std::span<const Grid> grids);

// "dir/specimen.h5" -> "dir/specimen.xdmf".
std::string path_beside(const std::string& h5_path);

}  // namespace aerobpm::xdmf
