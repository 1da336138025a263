#include "io/xdmf.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"

namespace aerobpm::xdmf {

namespace {

const char* number_type(Number n) {
  switch (n) {
    case Number::float64: return R"(NumberType="Float" Precision="8")";
    case Number::uint32: return R"(NumberType="UInt" Precision="4")";
    case Number::uint8: return R"(NumberType="UChar" Precision="1")";
  }
  return "";
}

// Names and paths as XML text: a file called "R&D <v2>.h5" must not end the element or start an entity.
std::string escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string data_item(const std::string& h5, const std::string& dataset, std::size_t rows, std::size_t columns,
                      Number type, const char* indent) {
  // An empty path makes a grid ParaView cannot read (it once slipped through for the final states).
  if (dataset.empty()) throw std::logic_error(fmt::format("xdmf: a data item of {} has no dataset path", h5));
  const std::string dims = columns == 1 ? fmt::format("{}", rows) : fmt::format("{} {}", rows, columns);
  return fmt::format("{}<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}:{}</DataItem>\n", indent, dims,
                     number_type(type), escaped(h5), escaped(dataset));
}

std::string topology(const std::string& h5, const Grid& g) {
  if (g.topology == Topology::points)
    return fmt::format("      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n",
                       g.points) +
           data_item(h5, g.connectivity, g.points, 1, Number::uint32, "        ") + "      </Topology>\n";
  return fmt::format("      <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" NodesPerElement=\"2\">\n",
                     g.lines) +
         data_item(h5, g.connectivity, g.lines, 2, Number::uint32, "        ") + "      </Topology>\n";
}

std::string field(const std::string& h5, const Grid& g, const Field& f) {
  if (f.components != 1 && f.components != 3)
    throw std::invalid_argument(fmt::format("xdmf: field {} has {} components; 1 or 3 are supported", f.name,
                                            f.components));
  const bool per_point = g.topology == Topology::points;
  return fmt::format("      <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n", escaped(f.name),
                     f.components == 1 ? "Scalar" : "Vector", per_point ? "Node" : "Cell") +
         data_item(h5, f.dataset, per_point ? g.points : g.lines, f.components, f.type, "        ") +
         "      </Attribute>\n";
}

std::string grid(const std::string& h5, const Grid& g) {
  std::string out = fmt::format("    <Grid Name=\"{}\" GridType=\"Uniform\">\n", escaped(g.name));
  out += topology(h5, g);
  out += "      <Geometry GeometryType=\"XYZ\">\n" +
         data_item(h5, g.geometry, g.points, 3, Number::float64, "        ") + "      </Geometry>\n";
  for (const Field& f : g.fields) out += field(h5, g, f);
  return out + "    </Grid>\n";
}

}  // namespace

std::string render(const std::string& h5_name, std::span<const Grid> grids) {
  std::string out = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  for (const Grid& g : grids) out += grid(h5_name, g);
  return out + "  </Domain>\n</Xdmf>\n";
}

void write(const std::string& xdmf_path, const std::string& h5_name, std::span<const Grid> grids) {
  write_file_atomically(xdmf_path, render(h5_name, grids));
}

void write(OutputSet& set, const std::string& xdmf_path, const std::string& h5_name, std::span<const Grid> grids) {
  set.write(xdmf_path, render(h5_name, grids));
}

std::string path_beside(const std::string& h5_path) {
  return std::filesystem::path(h5_path).replace_extension(".xdmf").string();
}

}  // namespace aerobpm::xdmf
