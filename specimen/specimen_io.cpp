#include "specimen/specimen_io.hpp"
#include "io/input_error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include <unistd.h>

#include "io/atomic_file.hpp"

namespace aerobpm {

namespace {

constexpr const char* kFormat = "aerobpm-specimen";
constexpr std::int64_t kFormatVersion = 1;

[[noreturn]] void bad(const h5::File& f, const std::string& object, const std::string& what) {
  throw InputFileError(fmt::format("{}: {}: {}", f.path(), object, what));
}

// A field the file stores at half its value: the file keeps the cylinder's radius (format version 1), the spec
// the diameter its config gives.
template <class D>  // double, or const double for writing
struct Halved {
  D& value;
};
template <class D>
Halved(D&) -> Halved<D>;  // clang before 17 does not deduce an aggregate's template arguments by itself
template <class T>
inline constexpr bool is_halved = false;
template <class D>
inline constexpr bool is_halved<Halved<D>> = true;

// Every field of the generator parameters, with its stored name (SI units in the names). One list serves the
// writer and the reader, so they cannot drift apart.
template <class Spec, class F>
void visit_spec(Spec& s, F&& f) {
  f("cylinder_radius_m", Halved{s.shape.diameter});
  f("cylinder_length_m", s.shape.length);
  f("cylinder_horizontal", s.shape.horizontal);
  f("particle_radius_m", s.particle_radius);
  f("bond_radius_m", s.bond_radius);
  f("bond_distance_m", s.bond_distance);
  f("packing_fraction", s.packing_fraction);
  f("particle_count", s.particle_count);
  f("packing_fraction_initial", s.packing_fraction_initial);
  f("overlap_tolerance", s.overlap_tolerance);
  f("max_iterations", s.max_iterations);
  f("relaxation", s.relaxation);
  f("momentum", s.momentum);
  f("coarse_graining", s.coarse_graining);
  f("seed", s.seed);
  f("particle_density_kg_m3", s.material.particle_density);
  f("particle_youngs_modulus_Pa", s.material.particle_youngs);
  f("particle_poisson_ratio", s.material.particle_poisson);
  f("bond_youngs_modulus_Pa", s.material.bond_youngs);
  f("bond_poisson_ratio", s.material.bond_poisson);
}

// Writes the visited fields as attributes of group: doubles as doubles, everything else as integers.
auto attribute_writer(h5::File& file, const std::string& group) {
  return [&file, group](const char* name, const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (is_halved<T>) file.set_attribute(group, name, 0.5 * v.value);
    else if constexpr (std::is_floating_point_v<T>) file.set_attribute(group, name, static_cast<double>(v));
    else if constexpr (std::is_signed_v<T>) file.set_attribute(group, name, static_cast<std::int64_t>(v));
    else file.set_attribute(group, name, static_cast<std::uint64_t>(v));
  };
}

auto attribute_reader(const h5::File& file, const std::string& group) {
  return [&file, group](const char* name, auto&& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (is_halved<T>) v.value = 2.0 * file.double_attribute(group, name);
    else if constexpr (std::is_floating_point_v<T>) v = file.double_attribute(group, name);
    else if constexpr (std::is_same_v<T, bool>) v = file.uint_attribute(group, name) != 0;
    else if constexpr (std::is_signed_v<T>) v = static_cast<T>(file.int_attribute(group, name));
    else v = static_cast<T>(file.uint_attribute(group, name));
  };
}

std::string join(const std::string& group, const char* name) { return group + "/" + name; }

void check_particles(const h5::File& f, const std::string& g, const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite())
      bad(f, join(g, "position"), fmt::format("particle {} has a non-finite position", i));
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0))
      bad(f, join(g, "radius"), fmt::format("particle {} has radius {} and mass {}; both must be > 0", i,
                                           p.radius[i], p.mass[i]));
  }
}

void check_bonds(const h5::File& f, const std::string& g, const Bonds& b, std::size_t n) {
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.first[k] >= b.second[k] || b.second[k] >= n)
      bad(f, join(g, "particles"),
          fmt::format("bond {} joins particles {} and {}; need first < second < {} (the particle count)", k,
                      b.first[k], b.second[k], n));
    if (static_cast<std::uint8_t>(b.status[k]) > static_cast<std::uint8_t>(BondStatus::broken))
      bad(f, join(g, "status"), fmt::format("bond {} has status {}; valid: 0 intact, 1 collapsed, 2 broken", k,
                                           static_cast<int>(b.status[k])));
    if (!(b.length0[k] > 0.0) || !(b.radius[k] > 0.0))
      bad(f, join(g, "length0"), fmt::format("bond {} has length0 {} and radius {}; both must be > 0", k,
                                            b.length0[k], b.radius[k]));
  }
}

void write_provenance(h5::File& f, const Provenance& p) {
  const std::string g = "/provenance";
  f.set_attribute(g, "format", p.format);
  f.set_attribute(g, "config_path", p.config_path);
  f.set_attribute(g, "atom_style", p.atom_style);
  f.set_attribute(g, "length_unit_m", p.length_unit);
  f.set_attribute(g, "density_unit_kg_m3", p.density_unit);
  f.set_attribute(g, "overlap_tolerance", p.overlap_tolerance);
  f.set_attribute(g, "bonds_by_distance", static_cast<std::uint64_t>(p.bonds_by_distance));
  f.set_attribute(g, "sources", static_cast<std::uint64_t>(p.sources.size()));
  for (std::size_t k = 0; k < p.sources.size(); ++k) {
    f.set_attribute(g, fmt::format("source_{}_role", k), p.sources[k].role);
    f.set_attribute(g, fmt::format("source_{}_path", k), p.sources[k].path);
    f.set_attribute(g, fmt::format("source_{}_sha256", k), p.sources[k].sha256);
  }
}

Provenance read_provenance(const h5::File& f) {
  Provenance p;
  const std::string g = "/provenance";
  if (!f.exists(g)) return p;
  p.format = f.string_attribute(g, "format");
  if (p.format.empty()) bad(f, g, "attribute format is empty");
  p.config_path = f.string_attribute(g, "config_path");
  p.atom_style = f.string_attribute(g, "atom_style");
  p.length_unit = f.double_attribute(g, "length_unit_m");
  p.density_unit = f.double_attribute(g, "density_unit_kg_m3");
  p.overlap_tolerance = f.double_attribute(g, "overlap_tolerance");
  p.bonds_by_distance = f.uint_attribute(g, "bonds_by_distance") != 0;
  const std::uint64_t n = f.uint_attribute(g, "sources");
  if (n > 16) bad(f, g, fmt::format("records {} source files; an import has at most 2", n));
  for (std::uint64_t k = 0; k < n; ++k)
    p.sources.push_back({f.string_attribute(g, fmt::format("source_{}_role", k)),
                         f.string_attribute(g, fmt::format("source_{}_path", k)),
                         f.string_attribute(g, fmt::format("source_{}_sha256", k))});
  return p;
}

}  // namespace

void write_particles(h5::File& f, const Particles& p, const std::string& g) {
  f.write(join(g, "position"), std::span<const Vec3>(p.position));
  f.write(join(g, "velocity"), std::span<const Vec3>(p.velocity));
  f.write(join(g, "angular_velocity"), std::span<const Vec3>(p.angular_velocity));
  f.write(join(g, "radius"), std::span<const double>(p.radius));
  f.write(join(g, "mass"), std::span<const double>(p.mass));
  f.write(join(g, "inertia"), std::span<const double>(p.inertia));
  f.write(join(g, "youngs_modulus"), std::span<const double>(p.youngs_modulus));
  f.write(join(g, "poisson"), std::span<const double>(p.poisson));
  f.write(join(g, "prescribed"), std::span<const std::uint8_t>(p.prescribed));
  // Only for the XDMF file: the vertex cells of the point grid (see xdmf::Grid::connectivity).
  std::vector<std::uint32_t> vertex(p.size());
  std::iota(vertex.begin(), vertex.end(), 0u);
  f.write(join(g, "vertex_index"), std::span<const std::uint32_t>(vertex));
}

void write_bonds(h5::File& f, const Bonds& b, const std::string& g) {
  std::vector<std::uint32_t> ends(2 * b.size());
  for (std::size_t k = 0; k < b.size(); ++k) ends[2 * k] = b.first[k], ends[2 * k + 1] = b.second[k];
  std::vector<std::uint8_t> status(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) status[k] = static_cast<std::uint8_t>(b.status[k]);
  f.write(join(g, "particles"), std::span<const std::uint32_t>(ends), 2);
  f.write(join(g, "length0"), std::span<const double>(b.length0));
  f.write(join(g, "radius"), std::span<const double>(b.radius));
  f.write(join(g, "youngs_modulus"), std::span<const double>(b.youngs_modulus));
  f.write(join(g, "poisson"), std::span<const double>(b.poisson));
  f.write(join(g, "status"), std::span<const std::uint8_t>(status));
  f.write(join(g, "max_compression"), std::span<const double>(b.max_compression));
  f.write(join(g, "tangential_force"), std::span<const Vec3>(b.tangential_force));
  f.write(join(g, "bending_moment"), std::span<const Vec3>(b.bending_moment));
  f.write(join(g, "torsion_moment"), std::span<const double>(b.torsion_moment));
}

Particles read_particles(const h5::File& f, const std::string& g) {
  Particles p;
  p.position = f.read_vec3(join(g, "position"));
  const std::size_t n = p.position.size();
  p.velocity = f.read_vec3(join(g, "velocity"), n);
  p.angular_velocity = f.read_vec3(join(g, "angular_velocity"), n);
  p.radius = f.read<double>(join(g, "radius"), n);
  p.mass = f.read<double>(join(g, "mass"), n);
  p.inertia = f.read<double>(join(g, "inertia"), n);
  p.youngs_modulus = f.read<double>(join(g, "youngs_modulus"), n);
  p.poisson = f.read<double>(join(g, "poisson"), n);
  p.prescribed = f.read<std::uint8_t>(join(g, "prescribed"), n);
  p.force.assign(n, Vec3::Zero());
  p.moment.assign(n, Vec3::Zero());
  check_particles(f, g, p);
  return p;
}

Bonds read_bonds(const h5::File& f, std::size_t n_particles, const std::string& g) {
  Bonds b;
  const std::vector<std::uint32_t> ends = f.read<std::uint32_t>(join(g, "particles"), {}, 2);
  const std::size_t n = ends.size() / 2;
  b.first.resize(n), b.second.resize(n);
  for (std::size_t k = 0; k < n; ++k) b.first[k] = ends[2 * k], b.second[k] = ends[2 * k + 1];
  b.length0 = f.read<double>(join(g, "length0"), n);
  b.radius = f.read<double>(join(g, "radius"), n);
  b.youngs_modulus = f.read<double>(join(g, "youngs_modulus"), n);
  b.poisson = f.read<double>(join(g, "poisson"), n);
  const std::vector<std::uint8_t> status = f.read<std::uint8_t>(join(g, "status"), n);
  b.status.resize(n);
  for (std::size_t k = 0; k < n; ++k) b.status[k] = static_cast<BondStatus>(status[k]);
  b.max_compression = f.read<double>(join(g, "max_compression"), n);
  b.tangential_force = f.read_vec3(join(g, "tangential_force"), n);
  b.bending_moment = f.read_vec3(join(g, "bending_moment"), n);
  b.torsion_moment = f.read<double>(join(g, "torsion_moment"), n);
  check_bonds(f, g, b, n_particles);
  return b;
}

std::vector<xdmf::Grid> xdmf_grids(std::size_t n, std::size_t nb, const std::string& pg, const std::string& bg) {
  using xdmf::Number;
  xdmf::Grid particles{"particles", xdmf::Topology::points, n, join(pg, "position"), 0, join(pg, "vertex_index"), {}};
  particles.fields = {{"radius", join(pg, "radius"), 1, Number::float64},
                      {"mass", join(pg, "mass"), 1, Number::float64},
                      {"youngs_modulus", join(pg, "youngs_modulus"), 1, Number::float64},
                      {"prescribed", join(pg, "prescribed"), 1, Number::uint8},
                      {"velocity", join(pg, "velocity"), 3, Number::float64},
                      {"angular_velocity", join(pg, "angular_velocity"), 3, Number::float64}};
  xdmf::Grid bonds{"bonds", xdmf::Topology::lines, n, join(pg, "position"), nb, join(bg, "particles"), {}};
  bonds.fields = {{"length0", join(bg, "length0"), 1, Number::float64},
                  {"radius", join(bg, "radius"), 1, Number::float64},
                  {"youngs_modulus", join(bg, "youngs_modulus"), 1, Number::float64},
                  {"status", join(bg, "status"), 1, Number::uint8},
                  {"max_compression", join(bg, "max_compression"), 1, Number::float64},
                  {"tangential_force", join(bg, "tangential_force"), 3, Number::float64},
                  {"bending_moment", join(bg, "bending_moment"), 3, Number::float64},
                  {"torsion_moment", join(bg, "torsion_moment"), 1, Number::float64}};
  return {particles, bonds};
}

void check_writable_folder(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(path).parent_path();
  const auto refuse = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("{}: cannot write {}: {}", path, what, why));
  };
  // "-" is stdout to many tools; aerobpm writes its files atomically, which a stream cannot be.
  if (path == "-") refuse("'-' would be a file named '-' (aerobpm writes no files to stdout); give a file name");
  std::error_code error;  // a name too long, a folder that is a file: the system's reason, not an exception
  const fs::file_status status = fs::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory && error != std::errc::not_a_directory)
    refuse(error.message());
  if (fs::is_directory(status)) refuse("it is a folder; give a file name (e.g. specimen.h5)");
  if (folder.empty()) return;
  if (fs::exists(folder) && !fs::is_directory(folder)) refuse(fmt::format("{} is a file, not a folder", folder.string()));
  if (!fs::exists(folder)) refuse(fmt::format("folder {} does not exist", folder.string()));
  if (access(folder.c_str(), W_OK) != 0) refuse(fmt::format("folder {} is not writable", folder.string()));
}

void save_specimen(const std::string& path, const Specimen& s) {
  check_writable_folder(path);
  h5::File f = h5::File::create(path);
  f.set_attribute("/", "format", std::string(kFormat));
  f.set_attribute("/", "format_version", kFormatVersion);
  f.set_attribute("/", "aerobpm_version", s.version);
  f.set_attribute("/", "seed", static_cast<std::uint64_t>(s.spec.seed));
  f.write_string("/config", s.config_text);
  visit_spec(s.spec, attribute_writer(f, "/generator"));
  visit_stats(s.stats, attribute_writer(f, "/stats"));
  write_particles(f, s.particles);
  write_bonds(f, s.bonds);
  if (!s.provenance.empty()) write_provenance(f, s.provenance);
  OutputSet set;  // the .h5 and the .xdmf that refers to it
  f.close(set);
  const auto grids = xdmf_grids(s.particles.size(), s.bonds.size());
  xdmf::write(set, xdmf::path_beside(path), std::filesystem::path(path).filename().string(), grids);
  set.commit();
}

Specimen load_specimen(const std::string& path) {
  const h5::File f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.string_attribute("/", "format") != kFormat)
    bad(f, "/", fmt::format("not an aerobpm specimen (attribute format is not \"{}\")", kFormat));
  const std::int64_t version = f.int_attribute("/", "format_version");
  if (version < 1 || version > kFormatVersion)
    bad(f, "/", fmt::format("specimen format version {} is not supported (this build reads 1 to {})", version,
                            kFormatVersion));
  Specimen s;
  s.version = f.string_attribute("/", "aerobpm_version");
  s.config_text = f.read_string("/config");
  visit_spec(s.spec, attribute_reader(f, "/generator"));
  visit_stats(s.stats, attribute_reader(f, "/stats"));
  s.particles = read_particles(f);
  s.bonds = read_bonds(f, s.particles.size());
  s.provenance = read_provenance(f);
  if (s.stats.particles != s.particles.size() || s.stats.bonds != s.bonds.size())
    bad(f, "/stats", fmt::format("records {} particles and {} bonds, but the datasets hold {} and {}",
                                 s.stats.particles, s.stats.bonds, s.particles.size(), s.bonds.size()));
  if (f.uint_attribute("/", "seed") != s.spec.seed)
    bad(f, "/", "attribute seed differs from /generator seed");
  return s;
}

}  // namespace aerobpm
