#include "specimen/specimen_import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "io/input_error.hpp"
#include "io/sha256.hpp"
#include "io/text.hpp"
#include "specimen/bonding.hpp"
#include "specimen/cylinder.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

namespace aerobpm {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A LAMMPS coordinate after unwrapping by its image flags, in metres: within it squared distances do not overflow
// and the cell grid of the overlap search stays finite (the coordinates as read are held to max_coordinate()).
constexpr double kCoordinateMax = 1e6;

constexpr std::array<Field<ImportOptions>, 3> kOptions{{
    {{"length_unit_m", 1.0, 1e-12, 1e3, "metres per length unit of the files (1e-6: micrometres)"},
     &ImportOptions::length_unit},
    {{"density_unit_kg_m3", 1.0, 1e-12, 1e12, "kg/m^3 per density unit of a LAMMPS file (1000: g/cm^3)"},
     &ImportOptions::density_unit},
    {{"overlap_tolerance", 1.0, 0.0, 0.5,
      "largest overlap r_i + r_j - d of two particles, as a fraction of the smaller radius"},
     &ImportOptions::overlap_tolerance},
}};

// The plausible geometry of a specimen, from the ranges a specimen config declares: a particle radius and a bond
// radius within [particles] / [bonds] radius_um's range, a coordinate within the largest cylinder's length. A value
// outside comes from a wrong --length-unit or a corrupt file, and is refused rather than simulated.
struct Range {
  double lo, hi;  // m
};
Range declared_range(const ParamSpec& spec) { return {spec.min * spec.to_si, spec.max * spec.to_si}; }
Range twice(Range r) { return {2.0 * r.lo, 2.0 * r.hi}; }
Range particle_radius_range() { return declared_range(declared(particle_params(), "radius_um")); }
Range bond_radius_range() { return declared_range(declared(bond_params(), "radius_um")); }
double max_coordinate() { return declared_range(declared(cylinder_params(), "length_mm")).hi; }
// A bond joins two spheres whose surfaces are at most their two radii apart (the generator's bonds span about
// 1.2 (r_i + r_j)), and its L0 is within a strain of -0.5 to 1 of the centre distance (a strain beyond the
// largest yield strain of 1 would break it at once).
constexpr double kMaxBondSpan = 2.0;  // centre distance / (r_i + r_j)
constexpr double kMinLength0 = 0.5, kMaxLength0 = 2.0;  // L0 / centre distance

[[noreturn]] void fail_at(const std::string& file, std::size_t line, const std::string& what) {
  throw InputFileError(fmt::format("{}:{}: {}", file, line, what));
}
[[noreturn]] void fail_in(const std::string& file, const std::string& what) {
  throw InputFileError(fmt::format("{}: {}", file, what));
}

// A text file as lines (a UTF-8 byte-order mark and the '\r' of CRLF line ends removed) and the SHA-256 of its
// bytes, both from one read.
struct TextFile {
  std::string path, sha256;
  std::vector<std::string> lines;  // lines[k] is line k + 1
};

TextFile read_text(const std::string& path) {
  if (std::filesystem::is_directory(path)) fail_in(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_in(path, fmt::format("cannot open: {}", std::strerror(errno)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail_in(path, fmt::format("cannot read: {}", std::strerror(errno)));
  TextFile f;
  f.path = path;
  const std::string bytes = buffer.str();
  f.sha256 = sha256_hex(bytes);
  std::string_view rest(bytes);
  if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    if (line.ends_with('\r')) line.remove_suffix(1);
    f.lines.emplace_back(line);
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return f;
}

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t k = s.find(',');
    out.push_back(trim(s.substr(0, k)));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k;
    const std::size_t start = k;
    while (k < s.size() && s[k] != ' ' && s[k] != '\t') ++k;
    if (k > start) out.push_back(s.substr(start, k - start));
  }
  return out;
}

// The whole field as a number (a leading '+' allowed), or nothing. Decimal text with up to 17 significant digits
// reads back the double that {:.17g} wrote, bit for bit.
std::optional<double> to_double(std::string_view s) {
  if (s.starts_with('+')) s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}
std::optional<std::int64_t> to_integer(std::string_view s) {
  if (s.starts_with('+')) s.remove_prefix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// Metres per unit of a length, and where it comes from (for messages: "--length-unit 1e-06").
struct Unit {
  double metres = 1.0;
  std::string shown;
};
Unit option_unit(double metres) { return {metres, fmt::format("--length-unit {}", metres)}; }

// Readers of one field of a line that fail naming the file, the line, the column and the text.
struct LineReader {
  const std::string& file;
  std::size_t line;
  double finite(std::string_view text, std::string_view column) const {
    const std::optional<double> v = to_double(text);
    if (!v) fail_at(file, line, fmt::format("{} '{}' is not a number", column, text));
    if (!std::isfinite(*v)) fail_at(file, line, fmt::format("{} = {} is not finite", column, text));
    return *v;
  }
  double positive(std::string_view text, std::string_view column) const {
    const double v = finite(text, column);
    if (!(v > 0.0)) fail_at(file, line, fmt::format("{} = {} must be > 0", column, text));
    return v;
  }
  std::int64_t integer(std::string_view text, std::string_view column) const {
    const std::optional<std::int64_t> v = to_integer(text);
    if (!v) fail_at(file, line, fmt::format("{} '{}' is not an integer", column, text));
    return *v;
  }
  // A positive length in metres (the file's value times the length unit) within the plausible range.
  double size(std::string_view text, std::string_view column, const Unit& unit, Range range) const {
    return within(positive(text, column), text, column, unit, range);
  }
  // A coordinate in metres within +-max_coordinate().
  double coordinate(std::string_view text, std::string_view column, const Unit& unit) const {
    return within(finite(text, column), text, column, unit, {-max_coordinate(), max_coordinate()});
  }
  double within(double value, std::string_view text, std::string_view column, const Unit& unit, Range range) const {
    const double v = value * unit.metres;
    if (!(v >= range.lo && v <= range.hi))
      fail_at(file, line,
              fmt::format("{} = {} is {:.6g} m with {}, outside the plausible range [{:g}, {:g}] m (check the "
                          "length unit)",
                          column, text, v, unit.shown, range.lo, range.hi));
    return v;
  }
};

// ---- CSV ----

// A column of a CSV header: its position (-1: absent) and, for a length, its unit (from a suffix of its name,
// "x_um", else the --length-unit), and the name as the header writes it (for messages).
struct CsvColumn {
  int at = -1;
  Unit unit;
  std::string name;
};

// Length columns may name their unit, as MUSEN's and LIGGGHTS's exports do: x_m, radius_mm, L0_um.
constexpr std::array<std::pair<std::string_view, double>, 3> kUnitSuffixes{{{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}}};
constexpr std::array<std::string_view, 5> kLengthColumns{"x", "y", "z", "radius", "length0"};

// The declared name a header field stands for ("X_mm" -> "x" in mm, "L0" -> "length0"); the name itself when it is
// none of them (then not found).
std::pair<std::string, std::optional<double>> column_meaning(std::string_view field) {
  std::string name = lower(field);
  std::optional<double> unit;
  for (const auto& [suffix, metres] : kUnitSuffixes) {
    const std::string tail = "_" + std::string(suffix);
    if (name.size() > tail.size() && name.ends_with(tail)) {
      std::string base = name.substr(0, name.size() - tail.size());
      if (base == "l0") base = "length0";
      if (std::find(kLengthColumns.begin(), kLengthColumns.end(), base) == kLengthColumns.end()) continue;
      name = base, unit = metres;
      break;
    }
  }
  if (name == "l0") name = "length0";
  return {name, unit};
}

// The columns of a CSV file from its header: each declared name's position and unit; required and optional names
// only.
std::vector<CsvColumn> csv_columns(const std::string& file, std::size_t line, std::string_view header,
                                   const std::vector<std::string_view>& required,
                                   const std::vector<std::string_view>& optional, std::string_view kind,
                                   const Unit& length_unit) {
  std::vector<std::string_view> names = required;
  names.insert(names.end(), optional.begin(), optional.end());
  std::vector<CsvColumn> columns(names.size());
  const std::vector<std::string_view> fields = split_commas(header);
  const auto accepted = [&] {
    std::string s;
    for (auto n : required) s += fmt::format("{}{}", s.empty() ? "" : ", ", n);
    for (auto n : optional) s += fmt::format(", {} (optional)", n);
    return s + ", any order; a length column may name its unit: x_m, x_mm, x_um; L0 stands for length0";
  };
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const auto [name, unit] = column_meaning(fields[c]);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      fail_at(file, line, fmt::format("unknown column '{}' in the header of a {} file (its columns: {})", fields[c],
                                      kind, accepted()));
    CsvColumn& col = columns[static_cast<std::size_t>(it - names.begin())];
    if (col.at >= 0)
      fail_at(file, line, fmt::format("column '{}' appears twice in the header (also as '{}')", fields[c], col.name));
    col.at = static_cast<int>(c);
    col.name = std::string(fields[c]);
    col.unit = unit ? Unit{*unit, fmt::format("its unit, {} m", *unit)} : length_unit;
  }
  for (std::size_t k = 0; k < required.size(); ++k)
    if (columns[k].at < 0)
      fail_at(file, line, fmt::format("the header lacks column '{}' (a {} file has the columns: {})", required[k],
                                      kind, accepted()));
  return columns;
}

bool skipped_csv_line(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

// Calls row(reader, fields, columns) for every data line; returns the columns of the header.
template <class Row>
std::vector<CsvColumn> for_each_csv_row(const TextFile& f, const std::vector<std::string_view>& required,
                                        const std::vector<std::string_view>& optional, std::string_view kind,
                                        const Unit& length_unit, Row&& row) {
  std::vector<CsvColumn> columns;
  std::size_t header_fields = 0;
  for (std::size_t k = 0; k < f.lines.size(); ++k) {
    const std::string_view line = f.lines[k];
    if (skipped_csv_line(line)) continue;
    if (columns.empty()) {
      columns = csv_columns(f.path, k + 1, line, required, optional, kind, length_unit);
      header_fields = split_commas(line).size();
      continue;
    }
    const std::vector<std::string_view> fields = split_commas(line);
    if (fields.size() != header_fields)
      fail_at(f.path, k + 1,
              fmt::format("{} fields, but the header names {} columns", fields.size(), header_fields));
    row(LineReader{f.path, k + 1}, fields, columns);
  }
  if (columns.empty())
    fail_in(f.path, fmt::format("no header line (a {} file starts with its column names, e.g. {})", kind,
                                fmt::format("{}", required.front())));
  return columns;
}

// ---- LAMMPS ----

enum class AtomColumn { id, type, molecule, diameter, density, x, y, z, charge };

// The Atoms columns of an atom style; std::nullopt for a style without a diameter or one this reader does not
// know. Hybrid: id type x y z, then each sub-style's own columns, a column already listed not repeated.
std::optional<std::vector<AtomColumn>> atom_columns(const std::vector<std::string_view>& style) {
  using C = AtomColumn;
  if (style.empty()) return std::nullopt;
  if (style.size() == 1 && style[0] == "sphere")
    return std::vector{C::id, C::type, C::diameter, C::density, C::x, C::y, C::z};
  if (style.size() == 1 && style[0] == "bpm/sphere")
    return std::vector{C::id, C::molecule, C::type, C::diameter, C::density, C::x, C::y, C::z};
  if (style[0] != "hybrid" || style.size() < 2) return std::nullopt;
  std::vector<C> cols{C::id, C::type, C::x, C::y, C::z};
  const auto add = [&](C c) {
    if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
  };
  for (std::size_t k = 1; k < style.size(); ++k) {
    const std::string_view s = style[k];
    if (s == "sphere") add(C::diameter), add(C::density);
    else if (s == "bpm/sphere") add(C::molecule), add(C::diameter), add(C::density);
    else if (s == "bond" || s == "angle" || s == "molecular") add(C::molecule);
    else if (s == "full") add(C::molecule), add(C::charge);
    else if (s == "charge") add(C::charge);
    else if (s == "atomic") continue;
    else return std::nullopt;
  }
  if (std::find(cols.begin(), cols.end(), C::diameter) == cols.end()) return std::nullopt;
  return cols;
}

std::string_view column_name(AtomColumn c) {
  switch (c) {
    case AtomColumn::id: return "atom-ID";
    case AtomColumn::type: return "atom-type";
    case AtomColumn::molecule: return "molecule-ID";
    case AtomColumn::diameter: return "diameter";
    case AtomColumn::density: return "density";
    case AtomColumn::x: return "x";
    case AtomColumn::y: return "y";
    case AtomColumn::z: return "z";
    case AtomColumn::charge: return "q";
  }
  return "?";
}

struct LammpsHeader {
  std::int64_t atoms = 0, bonds = 0, atom_types = 0, bond_types = 0;
  std::int64_t angles = 0, dihedrals = 0, impropers = 0, angle_types = 0, dihedral_types = 0, improper_types = 0;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool triclinic = false;
  std::map<std::string, std::size_t> line_of;  // the line of each count ("atoms" -> 3)
};

// The line without its comment, and the comment (after '#') trimmed.
std::pair<std::string_view, std::string_view> split_comment(std::string_view line) {
  const std::size_t k = line.find('#');
  if (k == std::string_view::npos) return {trim(line), {}};
  return {trim(line.substr(0, k)), trim(line.substr(k + 1))};
}

bool starts_section(std::string_view content) {
  return !content.empty() && ((content.front() >= 'A' && content.front() <= 'Z') ||
                              (content.front() >= 'a' && content.front() <= 'z'));
}

void read_header_line(const std::string& file, std::size_t line, std::string_view content, LammpsHeader& h) {
  const std::vector<std::string_view> words = split_words(content);
  std::size_t numbers = 0;
  while (numbers < words.size() && to_double(words[numbers])) ++numbers;
  std::string keyword;
  for (std::size_t k = numbers; k < words.size(); ++k) keyword += fmt::format("{}{}", k > numbers ? " " : "", words[k]);
  const LineReader r{file, line};
  const auto count = [&](std::int64_t& out) {
    if (numbers != 1) fail_at(file, line, fmt::format("'{}' needs one count before it", keyword));
    out = r.integer(words[0], keyword);
    h.line_of[keyword] = line;
    if (out < 0) fail_at(file, line, fmt::format("{} = {} must be >= 0", keyword, out));
  };
  // LAMMPS counts types in an int; within it, the N (N + 1) / 2 entries of PairIJ Coeffs fit an int64_t.
  const auto types = [&](std::int64_t& out) {
    count(out);
    if (out > std::numeric_limits<std::int32_t>::max())
      fail_at(file, line, fmt::format("{} = {}: LAMMPS allows at most {}", keyword, out,
                                      std::numeric_limits<std::int32_t>::max()));
  };
  std::int64_t ignored = 0;
  const auto bounds = [&](int axis) {
    if (numbers != 2) fail_at(file, line, fmt::format("'{}' needs two numbers before it", keyword));
    h.lo[axis] = r.finite(words[0], "the lower box bound");
    h.hi[axis] = r.finite(words[1], "the upper box bound");
    if (!(h.lo[axis] < h.hi[axis])) fail_at(file, line, fmt::format("box bounds {} {}: need lo < hi", words[0], words[1]));
  };
  if (keyword == "atoms") count(h.atoms);
  else if (keyword == "bonds") count(h.bonds);
  else if (keyword == "atom types") types(h.atom_types);
  else if (keyword == "bond types") types(h.bond_types);
  else if (keyword == "angles") count(h.angles);
  else if (keyword == "dihedrals") count(h.dihedrals);
  else if (keyword == "impropers") count(h.impropers);
  else if (keyword == "angle types") types(h.angle_types);
  else if (keyword == "dihedral types") types(h.dihedral_types);
  else if (keyword == "improper types") types(h.improper_types);
  else if (keyword.starts_with("extra") && (keyword.ends_with("per atom") || keyword.ends_with("per/atom")))
    count(ignored);
  else if (keyword == "xlo xhi") bounds(0);
  else if (keyword == "ylo yhi") bounds(1);
  else if (keyword == "zlo zhi") bounds(2);
  else if (keyword == "xy xz yz") {
    if (numbers != 3) fail_at(file, line, "'xy xz yz' needs three numbers before it");
    for (int k = 0; k < 3; ++k) h.triclinic |= r.finite(words[k], "a tilt factor") != 0.0;
  } else if (keyword == "ellipsoids" || keyword == "lines" || keyword == "triangles" || keyword == "bodies") {
    count(ignored);
    if (ignored != 0) fail_at(file, line, fmt::format("{} {}: aerobpm reads spheres only", ignored, keyword));
  } else {
    fail_at(file, line, fmt::format("unknown header line '{}' (expected counts such as 'N atoms', 'N bonds', "
                                    "'N atom types', box bounds 'lo hi xlo xhi', or a section name)",
                                    content));
  }
}

// A bond's span, L0 and radius against its two spheres (the limits above); refuse(what) throws, naming the bond.
template <class Refuse>
void check_bond_geometry(double d, double l0, double r, double r_i, double r_j, const Refuse& refuse) {
  if (d > kMaxBondSpan * (r_i + r_j))
    refuse(fmt::format(": their centres are {:.6g} m apart, {:.4g} times the sum of their radii {:.6g} m; a bond "
                       "joins spheres at most {:g} times that apart (a corrupt file or a wrong particle id?)",
                       d, d / (r_i + r_j), r_i + r_j, kMaxBondSpan));
  if (l0 < kMinLength0 * d || l0 > kMaxLength0 * d)
    refuse(fmt::format(": length0 {:.6g} m is {:.4g} times their centre distance {:.6g} m; it must be between {:g} "
                       "and {:g} times it (check the length unit)",
                       l0, l0 / d, d, kMinLength0, kMaxLength0));
  if (r > std::min(r_i, r_j) * (1.0 + 1e-12))
    refuse(fmt::format(": radius {:.6g} m is larger than the smaller particle radius {:.6g} m; a bond is at most "
                       "as wide as the spheres it joins",
                       r, std::min(r_i, r_j)));
}

}  // namespace

Fields<ImportOptions> import_option_params() { return kOptions; }

ImportedPacking read_csv_packing(const std::string& particles_csv, const std::string& bonds_csv,
                                 const ImportOptions& o) {
  ImportedPacking p;
  p.format = "csv";
  p.particle_file = particles_csv;
  p.bond_file = bonds_csv;
  const TextFile pf = read_text(particles_csv);
  p.particle_sha256 = pf.sha256;
  const Unit unit = option_unit(o.length_unit);
  for_each_csv_row(pf, {"id", "x", "y", "z", "radius"}, {}, "particles", unit,
                   [&](const LineReader& r, const auto& fields, const std::vector<CsvColumn>& col) {
                     const auto field = [&](std::size_t k) { return fields[std::size_t(col[k].at)]; };
                     const auto length = [&](std::size_t k) { return r.coordinate(field(k), col[k].name, col[k].unit); };
                     p.id.push_back(r.integer(field(0), col[0].name));
                     p.position.push_back(Vec3(length(1), length(2), length(3)));
                     p.radius.push_back(r.size(field(4), col[4].name, col[4].unit, particle_radius_range()));
                     p.line.push_back(r.line);
                   });
  if (bonds_csv.empty()) return p;
  const TextFile bf = read_text(bonds_csv);
  p.bond_sha256 = bf.sha256;
  for_each_csv_row(bf, {"id1", "id2"}, {"radius", "length0"}, "bonds", unit,
                   [&](const LineReader& r, const auto& fields, const std::vector<CsvColumn>& col) {
                     const auto field = [&](std::size_t k) { return fields[std::size_t(col[k].at)]; };
                     p.bond_a.push_back(r.integer(field(0), col[0].name));
                     p.bond_b.push_back(r.integer(field(1), col[1].name));
                     p.bond_radius.push_back(
                         col[2].at >= 0 ? r.size(field(2), col[2].name, col[2].unit, bond_radius_range()) : kNaN);
                     p.bond_length0.push_back(
                         col[3].at >= 0 ? r.positive(field(3), col[3].name) * col[3].unit.metres : kNaN);
                     p.bond_line.push_back(r.line);
                   });
  return p;
}

ImportedPacking read_lammps_data(const std::string& path, const ImportOptions& o) {
  const TextFile f = read_text(path);
  ImportedPacking p;
  p.format = "lammps-data";
  p.particle_file = p.bond_file = path;
  p.particle_sha256 = f.sha256;
  const Unit unit = option_unit(o.length_unit);
  if (f.lines.empty()) fail_in(path, "empty file (a LAMMPS data file starts with a title line, then its header)");
  LammpsHeader h;
  std::size_t k = 1;  // line 1 is the title
  for (; k < f.lines.size(); ++k) {
    const auto [content, comment] = split_comment(f.lines[k]);
    if (content.empty()) continue;
    if (starts_section(content)) break;
    read_header_line(path, k + 1, content, h);
  }
  // Sections: a name, then exactly as many entries as the header declares (blank and comment lines skipped).
  std::vector<std::string> seen;
  std::optional<std::vector<AtomColumn>> columns;
  for (; k < f.lines.size(); ++k) {
    const auto [content, comment] = split_comment(f.lines[k]);
    if (content.empty()) continue;
    const std::size_t section_line = k + 1;
    if (!starts_section(content))
      fail_at(path, section_line,
              fmt::format("'{}' follows the entries of the previous section: more entries than the header declares, "
                          "or a missing section name",
                          content));
    const std::string name(content);
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      fail_at(path, section_line, fmt::format("a second '{}' section", name));
    seen.push_back(name);
    std::int64_t count = 0;
    std::string count_key;  // the header line that declares the count
    const auto counted = [&](std::int64_t n, const char* key) { count = n, count_key = key; };
    if (name == "Atoms" || name == "Velocities") counted(h.atoms, "atoms");
    else if (name == "Masses" || name == "Pair Coeffs") counted(h.atom_types, "atom types");
    else if (name == "PairIJ Coeffs") counted(h.atom_types * (h.atom_types + 1) / 2, "atom types");
    else if (name == "Bonds") counted(h.bonds, "bonds");
    else if (name == "Bond Coeffs") counted(h.bond_types, "bond types");
    else if (name == "Angles") counted(h.angles, "angles");
    else if (name == "Angle Coeffs") counted(h.angle_types, "angle types");
    else if (name == "Dihedrals") counted(h.dihedrals, "dihedrals");
    else if (name == "Dihedral Coeffs") counted(h.dihedral_types, "dihedral types");
    else if (name == "Impropers") counted(h.impropers, "impropers");
    else if (name == "Improper Coeffs") counted(h.improper_types, "improper types");
    else
      fail_at(path, section_line,
              fmt::format("section '{}' is not read by aerobpm (it reads Atoms and Bonds, and skips Masses, "
                          "Velocities, Angles, Dihedrals, Impropers and the Coeffs sections)",
                          name));
    if (name == "Atoms") {
      const std::string style = o.atom_style.empty() ? std::string(comment) : o.atom_style;
      columns = atom_columns(split_words(style));
      if (!columns)
        fail_at(path, section_line,
                style.empty()
                    ? std::string("the Atoms section does not name its atom style ('Atoms # sphere'); give it "
                                  "(--atom-style sphere, bpm/sphere or e.g. \"hybrid bond sphere\")")
                    : fmt::format("atom style '{}' has no diameter or is not read by aerobpm (it reads sphere, "
                                  "bpm/sphere and hybrid with sphere or bpm/sphere, e.g. \"hybrid bond sphere\"; "
                                  "a file written by LAMMPS's write_data names only \"hybrid\": give the "
                                  "sub-styles with --atom-style)",
                                  style));
      p.atom_style = style;
    }
    std::int64_t read = 0;
    for (++k; read < count; ++k) {
      if (k >= f.lines.size())
        fail_at(path, f.lines.size(), fmt::format("the file ends after {} of the {} entries of section '{}' (line {})",
                                                   read, count, name, section_line));
      const auto [entry, entry_comment] = split_comment(f.lines[k]);
      if (entry.empty()) continue;
      // Entries start with a number: a word is the next section's name, the header's count too large.
      if (starts_section(entry))
        fail_at(path, k + 1,
                fmt::format("'{}' begins a section after {} of the {} entries of section '{}' (line {}) that the "
                            "header declares{}: correct the count '{} {}', or add the missing entries",
                            entry, read, count, name, section_line,
                            h.line_of.count(count_key) ? fmt::format(" on line {}", h.line_of[count_key]) : "",
                            count, count_key));
      ++read;
      const LineReader r{path, k + 1};
      const std::vector<std::string_view> w = split_words(entry);
      if (name == "Atoms") {
        const std::size_t n = columns->size();
        if (w.size() != n && w.size() != n + 3)
          fail_at(path, k + 1,
                  fmt::format("{} values; atom style '{}' has {} ({}), optionally followed by 3 image flags",
                              w.size(), p.atom_style, n, [&] {
                                std::string s;
                                for (AtomColumn c : *columns) s += fmt::format(" {}", column_name(c));
                                return s.substr(1);
                              }()));
        Vec3 x = Vec3::Zero();
        double radius = 0.0, density = 0.0;
        std::int64_t id = 0;
        for (std::size_t c = 0; c < n; ++c) {
          switch ((*columns)[c]) {
            case AtomColumn::id: id = r.integer(w[c], "atom-ID"); break;
            case AtomColumn::type: r.integer(w[c], "atom-type"); break;
            case AtomColumn::molecule: r.integer(w[c], "molecule-ID"); break;
            case AtomColumn::diameter: radius = 0.5 * r.size(w[c], "diameter", unit, twice(particle_radius_range())); break;
            case AtomColumn::density: density = r.positive(w[c], "density") * o.density_unit; break;
            case AtomColumn::x: x.x() = r.coordinate(w[c], "x", unit); break;
            case AtomColumn::y: x.y() = r.coordinate(w[c], "y", unit); break;
            case AtomColumn::z: x.z() = r.coordinate(w[c], "z", unit); break;
            case AtomColumn::charge: r.finite(w[c], "q"); break;
          }
        }
        if (w.size() == n + 3) {
          for (int a = 0; a < 3; ++a) {
            const std::int64_t image = r.integer(w[n + a], "image flag");
            if (image == 0) continue;
            if (h.triclinic)
              fail_at(path, k + 1, "non-zero image flags in a triclinic box: unwrap the positions first");
            x[a] += static_cast<double>(image) * (h.hi[a] - h.lo[a]) * o.length_unit;
            if (!(std::abs(x[a]) <= kCoordinateMax))
              fail_at(path, k + 1, fmt::format("image flag {} unwraps {} to {:g} m, outside [-{:g}, {:g}] m", image,
                                               "xyz"[a], x[a], kCoordinateMax, kCoordinateMax));
          }
          if (!(x.cwiseAbs().maxCoeff() <= max_coordinate()))
            fail_at(path, k + 1, fmt::format("the image flags move the centre to ({:.6g}, {:.6g}, {:.6g}) m, outside "
                                             "the plausible range [{:g}, {:g}] m",
                                             x.x(), x.y(), x.z(), -max_coordinate(), max_coordinate()));
        }
        p.id.push_back(id);
        p.position.push_back(x);
        p.radius.push_back(radius);
        p.density.push_back(density);
        p.line.push_back(k + 1);
      } else if (name == "Bonds") {
        if (w.size() != 4)
          fail_at(path, k + 1, fmt::format("{} values; a bond line has 4 (bond-ID bond-type atom1 atom2)", w.size()));
        r.integer(w[0], "bond-ID");
        r.integer(w[1], "bond-type");
        p.bond_a.push_back(r.integer(w[2], "atom1"));
        p.bond_b.push_back(r.integer(w[3], "atom2"));
        p.bond_radius.push_back(kNaN);
        p.bond_length0.push_back(kNaN);
        p.bond_line.push_back(k + 1);
      }
    }
    --k;  // the loop's ++k moves to the line after the last entry
  }
  if (h.atoms > 0 && !columns)
    fail_in(path, fmt::format("the header declares {} atoms but there is no Atoms section", h.atoms));
  if (h.bonds > 0 && std::find(seen.begin(), seen.end(), "Bonds") == seen.end())
    fail_in(path, fmt::format("the header declares {} bonds but there is no Bonds section", h.bonds));
  return p;
}

ImportResult build_imported_specimen(const ImportedPacking& in, const GeneratorSpec& config,
                                     const std::string& config_text, const ImportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = in.id.size();
  if (n == 0) fail_in(in.particle_file, "holds no particles");
  if (n > std::numeric_limits<std::uint32_t>::max())
    fail_in(in.particle_file, fmt::format("{} particles: at most {}", n, std::numeric_limits<std::uint32_t>::max()));
  ImportResult out;
  Specimen& s = out.specimen;
  s.version = AEROBPM_VERSION;
  s.config_text = config_text;
  s.spec = config;
  const SpecimenMaterial& m = config.material;

  // Particles in ascending id order; equal ids are neighbours then.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return in.id[a] < in.id[b]; });
  std::vector<std::int64_t> ids(n);
  std::vector<std::size_t> lines(n);
  Particles& p = s.particles;
  p.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t q = order[k];
    if (k > 0 && in.id[q] == ids[k - 1])
      fail_at(in.particle_file, in.line[q], fmt::format("particle id {} is also on line {}", in.id[q], lines[k - 1]));
    ids[k] = in.id[q], lines[k] = in.line[q];
    p.add(in.position[q], in.radius[q], m.particle_density, m.particle_youngs, m.particle_poisson);
  }
  const auto where = [&](std::uint32_t i) { return fmt::format("id {} (line {})", ids[i], lines[i]); };

  // Overlaps, over the pairs closer than the largest diameter (a cell grid: O(N)).
  double worst = -std::numeric_limits<double>::infinity();
  IndexPair worst_pair{0, 0};
  if (n >= 2) {
    const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
    for (const auto& [i, j] : pairs_closer_than(p.position, 2.0 * r_max)) {
      const double overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
      const double relative = overlap / std::min(p.radius[i], p.radius[j]);
      if (relative > worst) worst = relative, worst_pair = {i, j};
    }
  }
  if (worst > o.overlap_tolerance) {
    const auto [i, j] = worst_pair;
    fail_at(in.particle_file, lines[i],
            fmt::format("particles {} and {} overlap by {:.6g} m, {:.6g} of the smaller radius (the largest overlap "
                        "of the packing); the overlap tolerance is {}",
                        where(i), where(j), p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm(), worst,
                        o.overlap_tolerance));
  }

  // Bonds: ends as particle indices, first < second; sorted, duplicates are neighbours then.
  const std::size_t nb = in.bond_a.size();
  if (o.bonds_by_distance && nb > 0)
    fail_in(in.bond_file, fmt::format("holds {} bonds, and the bonds were asked to be made by distance "
                                      "(--bonds-by-distance): give one or the other",
                                      nb));
  if (!o.bonds_by_distance && nb == 0)
    fail_in(in.bond_file.empty() ? in.particle_file : in.bond_file,
            "no bonds (give a bonds file or a Bonds section, or make the bonds by the config's [bonds] distance_um: "
            "aerobpm import --bonds-by-distance)");
  const auto index_of = [&](std::int64_t id, std::size_t q) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it == ids.end() || *it != id)
      fail_at(in.bond_file, in.bond_line[q],
              fmt::format("bond to particle id {}, which {} does not hold", id, in.particle_file));
    return static_cast<std::uint32_t>(it - ids.begin());
  };
  struct End {
    std::uint32_t first, second;
    std::size_t source;  // index into the bond arrays of `in`
  };
  std::vector<End> ends(nb);
  for (std::size_t q = 0; q < nb; ++q) {
    const std::uint32_t a = index_of(in.bond_a[q], q), b = index_of(in.bond_b[q], q);
    if (a == b) fail_at(in.bond_file, in.bond_line[q], fmt::format("bond joins particle id {} to itself", in.bond_a[q]));
    ends[q] = {std::min(a, b), std::max(a, b), q};
  }
  std::stable_sort(ends.begin(), ends.end(), [](const End& x, const End& y) {
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  });
  Bonds& b = s.bonds;
  if (o.bonds_by_distance) {
    add_bonds(p, pairs_closer_than(p.position, config.bond_distance), config.bond_radius, m.bond_youngs,
              m.bond_poisson, b);
  } else {
    b.reserve(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      const End& e = ends[k];
      if (k > 0 && e.first == ends[k - 1].first && e.second == ends[k - 1].second)
        fail_at(in.bond_file, in.bond_line[e.source],
                fmt::format("bond between particles id {} and id {} duplicates the bond on line {} (a-b and b-a are "
                            "the same bond)",
                            in.bond_a[e.source], in.bond_b[e.source], in.bond_line[ends[k - 1].source]));
      const std::uint32_t i = e.first, j = e.second;
      // As the generator: L0 the centre distance, radius min(r_b, r_i, r_j) (specimen/bonding.cpp).
      const double given_l0 = in.bond_length0[e.source], given_r = in.bond_radius[e.source];
      const double d = (p.position[i] - p.position[j]).norm();
      const double l0 = std::isnan(given_l0) ? d : given_l0;
      const double r = std::isnan(given_r) ? std::min({config.bond_radius, p.radius[i], p.radius[j]}) : given_r;
      const std::string bond = fmt::format("bond between particles id {} and id {}", ids[i], ids[j]);
      const auto refuse = [&](const std::string& what) { fail_at(in.bond_file, in.bond_line[e.source], bond + what); };
      if (!(l0 > 0.0)) refuse(fmt::format(" has length {} m; it must be > 0", l0));
      check_bond_geometry(d, l0, r, p.radius[i], p.radius[j], refuse);
      b.add(i, j, l0, r, m.bond_youngs, m.bond_poisson);
    }
  }

  // The spec describes the packing as far as it can: count and mean radius; the cylinder, bond radius and bond
  // distance stay the config's (the statistics refer to them); nothing was placed at random.
  s.spec.particle_count = n;
  s.spec.particle_radius = std::accumulate(p.radius.begin(), p.radius.end(), 0.0) / static_cast<double>(n);
  s.spec.seed = 0;
  s.stats = structure_stats(s.spec, p, b);
  s.spec.packing_fraction = s.stats.packing_fraction_final;
  s.stats.max_residual_overlap = std::max(worst, 0.0);
  s.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Provenance& pr = s.provenance;
  pr.format = in.format;
  pr.atom_style = in.atom_style;
  pr.length_unit = o.length_unit;
  pr.density_unit = o.density_unit;
  pr.overlap_tolerance = o.overlap_tolerance;
  pr.bonds_by_distance = o.bonds_by_distance;
  if (in.format == "lammps-data") {
    pr.sources.push_back({"lammps-data", in.particle_file, in.particle_sha256});
  } else {
    pr.sources.push_back({"particles", in.particle_file, in.particle_sha256});
    if (!in.bond_file.empty()) pr.sources.push_back({"bonds", in.bond_file, in.bond_sha256});
  }

  // What the user should know: spheres outside the config's cylinder, densities the config overrides.
  std::size_t outside = 0;
  double most = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = protrusion(config.shape, p.position[i], p.radius[i]);
    if (d > 1e-6 * p.radius[i]) ++outside, most = std::max(most, d);
  }
  if (outside > 0)
    out.warnings.push_back(fmt::format(
        "{} of {} particles stick out of the config's cylinder (diameter {} mm, length {} mm, base centre at the "
        "origin, axis along {}) by up to {:.4g} mm: the packing fraction and the near-surface share refer to that "
        "cylinder, and so does the stress of a compression unless [compression] particle_cross_section = true",
        outside, n, config.shape.diameter * 1e3, config.shape.length * 1e3, config.shape.horizontal ? "x" : "z",
        most * 1e3));
  if (!in.density.empty()) {
    const auto [lo, hi] = std::minmax_element(in.density.begin(), in.density.end());
    if (std::abs(*lo - m.particle_density) > 1e-9 * m.particle_density ||
        std::abs(*hi - m.particle_density) > 1e-9 * m.particle_density)
      out.warnings.push_back(fmt::format(
          "{}: the densities of the atoms range from {:.6g} to {:.6g} kg/m^3; the specimen takes the config's "
          "[material] particle_density_kg_m3 = {:.6g} (check the density unit)",
          in.particle_file, *lo, *hi, m.particle_density));
  }
  return out;
}

ImportResult import_csv_specimen(const std::string& particles_csv, const std::string& bonds_csv,
                                 const GeneratorSpec& config, const std::string& config_text,
                                 const std::string& config_name, const ImportOptions& options) {
  ImportResult r =
      build_imported_specimen(read_csv_packing(particles_csv, bonds_csv, options), config, config_text, options);
  r.specimen.provenance.config_path = config_name;
  return r;
}

ImportResult import_lammps_specimen(const std::string& data_file, const GeneratorSpec& config,
                                    const std::string& config_text, const std::string& config_name,
                                    const ImportOptions& options) {
  ImportResult r = build_imported_specimen(read_lammps_data(data_file, options), config, config_text, options);
  r.specimen.provenance.config_path = config_name;
  return r;
}

ImportResult import_csv_specimen(const std::string& particles_csv, const std::string& bonds_csv,
                                 const std::string& config_path, const ImportOptions& options) {
  std::string text;
  const GeneratorSpec config = load_generator_spec(config_path, &text);
  return import_csv_specimen(particles_csv, bonds_csv, config, text, config_path, options);
}

ImportResult import_lammps_specimen(const std::string& data_file, const std::string& config_path,
                                    const ImportOptions& options) {
  std::string text;
  const GeneratorSpec config = load_generator_spec(config_path, &text);
  return import_lammps_specimen(data_file, config, text, config_path, options);
}

std::string format_import_stats(const Specimen& s) {
  const SpecimenStats& t = s.stats;
  const Particles& p = s.particles;
  const auto [r_lo, r_hi] = std::minmax_element(p.radius.begin(), p.radius.end());
  std::string out;
  out += fmt::format("particles              {}  (radius mean {:.2f} um, min {:.2f} um, max {:.2f} um)\n", t.particles,
                     s.spec.particle_radius * 1e6, *r_lo * 1e6, *r_hi * 1e6);
  out += fmt::format("bonds                  {}  ({:.3f} bonds per particle, {} particles without a bond{})\n", t.bonds,
                     t.bonds_per_particle, t.unbonded_particles,
                     s.provenance.bonds_by_distance ? "; made by the config's distance" : "");
  if (t.bonds > 0)
    out += fmt::format("bond length            mean {:.1f} um, min {:.1f} um, max {:.1f} um\n", t.bond_length_mean * 1e6,
                       t.bond_length_min * 1e6, t.bond_length_max * 1e6);
  out += fmt::format("packing fraction       {:.4f} of the config's cylinder ({} mm x {} mm)\n",
                     t.packing_fraction_final, s.spec.shape.diameter * 1e3, s.spec.shape.length * 1e3);
  out += fmt::format("largest overlap        {:.3g} of the smaller radius; smallest gap {:.2f} um\n",
                     t.max_residual_overlap, t.min_gap * 1e6);
  out += fmt::format("near the surface       {:.1f} % of the particles (closer than the bond distance); "
                     "{:.3f} bonds per particle in the interior\n",
                     100.0 * t.boundary_fraction, t.interior_bonds_per_particle);
  for (const SourceFile& f : s.provenance.sources)
    out += fmt::format("source ({})  {}  sha256 {}\n", f.role, f.path, f.sha256);
  out += fmt::format("material               from {}", s.provenance.config_path);
  return out;
}

}  // namespace aerobpm
