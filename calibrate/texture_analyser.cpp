#include "calibrate/texture_analyser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/sha256.hpp"
#include "io/text.hpp"
#include "specimen/specimen_io.hpp"

namespace aerobpm {

namespace {

// A texture analyser's sample is millimetres to centimetres across: a size outside comes from a wrong unit
// (metres, micrometres) and is refused rather than converted.
constexpr std::array<Field<TextureOptions>, 6> kOptions{{
    {{"diameter_mm", units::mm, 1.0, 200.0, "diameter of the samples", "required"}, &TextureOptions::diameter},
    {{"height_mm", units::mm, 1.0, 200.0, "height of the samples before the test", "required"},
     &TextureOptions::height},
    {{"strain_spacing", 1.0, 1e-5, 0.1, "strain step of the curve's grid"}, &TextureOptions::strain_spacing},
    {{"trigger_force_N", 1.0, 0.0, 1000.0, "contact: the first row whose force reaches this"},
     &TextureOptions::trigger_force},
    {{"negative_force_tolerance", 1.0, 0.0, 1.0, "a force below -this x the file's largest force is refused"},
     &TextureOptions::negative_force_tolerance},
    {{"density_kg_m3", 1.0, 0.1, 2000.0, "aerogel density, written to the curve's header", "not written"},
     &TextureOptions::density},
}};

// The names of the columns as the instruments' software writes them (Exponent, Bluehill, testXpert), lower case,
// '_' and '-' read as blanks.
constexpr std::array<std::string_view, 7> kForceNames{
    "force", "load", "standard force", "compressive load", "compressive force", "kraft", "standardkraft"};
constexpr std::array<std::string_view, 9> kTravelNames{
    "travel",      "distance",        "displacement", "extension",  "compressive extension",
    "deformation", "standard travel", "weg",          "standardweg"};

struct Unit {
  std::string_view name;
  double si;
};
constexpr double kGramForce = 9.80665e-3;  // N; Exponent exports the force in g unless told otherwise
constexpr std::array<Unit, 8> kForceUnits{{{"N", 1.0},
                                           {"kN", 1e3},
                                           {"mN", 1e-3},
                                           {"g", kGramForce},
                                           {"gf", kGramForce},
                                           {"kg", 1e3 * kGramForce},
                                           {"kgf", 1e3 * kGramForce},
                                           {"lbf", 4.4482216152605}}};
constexpr std::array<Unit, 7> kLengthUnits{
    {{"mm", 1e-3}, {"m", 1.0}, {"cm", 1e-2}, {"um", 1e-6}, {"\xC2\xB5m", 1e-6}, {"\xCE\xBCm", 1e-6}, {"in", 0.0254}}};
// Units of the other columns an export has (time), so that "time_s" is read as time in s and not as a name.
constexpr std::array<std::string_view, 5> kOtherUnits{"s", "sec", "ms", "min", "%"};

[[noreturn]] void fail_at(const std::string& file, std::size_t line, const std::string& what) {
  throw InputFileError(fmt::format("{}:{}: {}", file, line, what));
}
[[noreturn]] void fail_in(const std::string& file, const std::string& what) {
  throw InputFileError(fmt::format("{}: {}", file, what));
}

std::string_view unquoted(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return s;
}

// The lines of a text (a UTF-8 byte-order mark and the '\r' of CRLF line ends removed); lines[k] is line k + 1.
std::vector<std::string_view> text_lines(std::string_view rest) {
  if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);
  std::vector<std::string_view> lines;
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    if (line.ends_with('\r')) line.remove_suffix(1);
    lines.push_back(line);
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return lines;
}

// A line's separator: a tab or a semicolon when it has one (the exports of locales with a decimal comma), else a
// comma.
char separator(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) return '\t';
  if (line.find(';') != std::string_view::npos) return ';';
  return ',';
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t k = s.find(sep);
    out.push_back(unquoted(s.substr(0, k)));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

bool all_empty(const std::vector<std::string_view>& fields) {
  return std::all_of(fields.begin(), fields.end(), [](std::string_view f) { return f.empty(); });
}

// The whole field as a number (a leading '+' allowed; a decimal comma where the separator is not a comma).
std::optional<double> to_double(std::string_view s, char sep) {
  std::string text(s.starts_with('+') ? s.substr(1) : s);
  if (sep != ',') std::replace(text.begin(), text.end(), ',', '.');
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

std::string unit_list(std::span<const Unit> units) {
  std::string s;
  for (const Unit& u : units) s += fmt::format("{}{}", s.empty() ? "" : ", ", u.name);
  return s;
}

std::optional<double> unit_factor(std::span<const Unit> units, const std::string& unit) {
  for (const Unit& u : units)
    if (lower(u.name) == unit) return u.si;
  return std::nullopt;
}

bool is_unit(const std::string& unit) {
  return unit_factor(kForceUnits, unit) || unit_factor(kLengthUnits, unit) ||
         std::find(kOtherUnits.begin(), kOtherUnits.end(), unit) != kOtherUnits.end();
}

// A header field as a name and a unit, both lower case: "Force (N)", "Distance [mm]", "Kraft / N" and "force_N"
// name their unit; the unit is empty when the field names none.
struct ColumnName {
  std::string name, unit;
};
ColumnName column_name(std::string_view field) {
  std::string s = lower(field), unit;
  const std::size_t slash = s.rfind('/');
  if (!s.empty() && (s.back() == ')' || s.back() == ']')) {
    const std::size_t open = s.rfind(s.back() == ')' ? '(' : '[');
    if (open != std::string::npos) unit = trim(s.substr(open + 1, s.size() - open - 2)), s.resize(open);
  } else if (slash != std::string::npos) {
    unit = trim(s.substr(slash + 1)), s.resize(slash);
  } else if (const std::size_t k = s.find_last_of("_ "); k != std::string::npos && is_unit(s.substr(k + 1))) {
    unit = s.substr(k + 1), s.resize(k);
  }
  std::string name;
  for (char c : s) {
    if (c == '_' || c == '-') c = ' ';
    if (c != ' ' || (!name.empty() && name.back() != ' ')) name += c;
  }
  return {std::string(trim(name)), unit};
}

std::string accepted_names() {
  std::string force, travel;
  for (auto n : kForceNames) force += fmt::format("{}{}", force.empty() ? "" : ", ", n);
  for (auto n : kTravelNames) travel += fmt::format("{}{}", travel.empty() ? "" : ", ", n);
  return fmt::format(
      "the accepted columns, any case: force ({}) and travel ({}), each with its unit if any: "
      "'Force (N)', 'Distance [mm]', 'force_N', 'Kraft / N'; or name them with --force-column and "
      "--travel-column",
      force, travel);
}

// What the header of an export holds: its separator, its field count and the two columns read.
struct Column {
  int at = -1;
  std::string name, unit;  // as the header writes it; the unit lower case (empty: none given)
  double si = 1.0;         // SI per unit of the file
};
struct Header {
  char sep = ',';
  std::size_t line = 0, fields = 0;
  Column force, travel;
};

// The column of one quantity in a header: the field named `given` (any case), else the one whose name is among
// `names`. Two fields that both qualify are an error; none: at = -1.
Column find_column(const std::vector<std::string_view>& fields, const std::string& given,
                   std::span<const std::string_view> names, std::string_view quantity, std::string_view option,
                   const std::string& source, std::size_t line) {
  Column col;
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const ColumnName n = column_name(fields[c]);
    const bool match =
        given.empty() ? std::find(names.begin(), names.end(), n.name) != names.end() : lower(fields[c]) == lower(given);
    if (!match) continue;
    if (col.at >= 0)
      fail_at(source, line,
              fmt::format("two {} columns, '{}' and '{}': choose one with {}", quantity, col.name, fields[c], option));
    col.at = static_cast<int>(c);
    col.name = std::string(fields[c]);
    col.unit = n.unit;
  }
  return col;
}

std::optional<Header> find_header(const std::vector<std::string_view>& fields, char sep, const TextureOptions& o,
                                  const std::string& source, std::size_t line) {
  Header h{sep, line, fields.size(), {}, {}};
  h.force = find_column(fields, o.force_column, kForceNames, "force", "--force-column", source, line);
  h.travel = find_column(fields, o.travel_column, kTravelNames, "travel", "--travel-column", source, line);
  if (h.force.at < 0 || h.travel.at < 0) return std::nullopt;
  if (h.force.at == h.travel.at)
    fail_at(source, line, fmt::format("column '{}' is named as both the force and the travel", h.force.name));
  return h;
}

// Why a line before the data is no header, for the message of a file whose header is not recognised.
std::string not_a_header(const std::vector<std::string_view>& fields, const TextureOptions& o,
                         const std::string& source, std::size_t line) {
  const bool force = find_column(fields, o.force_column, kForceNames, "force", "--force-column", source, line).at >= 0;
  const bool travel =
      find_column(fields, o.travel_column, kTravelNames, "travel", "--travel-column", source, line).at >= 0;
  const auto lacks = [](bool found, const std::string& given, std::string_view quantity, std::string_view option) {
    if (found) return std::string();
    return given.empty() ? fmt::format("no {} column", quantity) : fmt::format("no column '{}' ({})", given, option);
  };
  const std::string f = lacks(force, o.force_column, "force", "--force-column");
  const std::string t = lacks(travel, o.travel_column, "travel", "--travel-column");
  return f.empty() ? t : t.empty() ? f : f + " and " + t;
}

// A line of units right after the header (Bluehill: "(s),(mm),(N)"): every field empty or in brackets.
bool units_line(const std::vector<std::string_view>& fields) {
  return std::all_of(fields.begin(), fields.end(), [](std::string_view f) {
    return f.empty() ||
           (f.size() >= 2 && ((f.front() == '(' && f.back() == ')') || (f.front() == '[' && f.back() == ']')));
  });
}

// The units of the two columns: the header's own, else the units line's, else N and mm.
void resolve_units(Header& h, const std::vector<std::string_view>* units, const std::string& source, std::size_t line) {
  const auto resolve = [&](Column& c, std::span<const Unit> table, std::string_view quantity,
                           std::string_view fallback) {
    if (c.unit.empty() && units && static_cast<std::size_t>(c.at) < units->size()) {
      const std::string_view u = (*units)[static_cast<std::size_t>(c.at)];
      if (!u.empty()) c.unit = lower(trim(u.substr(1, u.size() - 2)));
    }
    if (c.unit.empty()) c.unit = lower(fallback);
    const std::optional<double> si = unit_factor(table, c.unit);
    if (!si)
      fail_at(
          source, line,
          fmt::format("column '{}': '{}' is not a {} unit (accepted: {})", c.name, c.unit, quantity, unit_list(table)));
    c.si = *si;
  };
  resolve(h.force, kForceUnits, "force", "N");
  resolve(h.travel, kLengthUnits, "length", "mm");
}

double field_value(std::string_view text, const Column& c, std::string_view quantity, char sep,
                   const std::string& source, std::size_t line) {
  const std::optional<double> v = to_double(text, sep);
  if (!v) fail_at(source, line, fmt::format("{} '{}' (column '{}') is not a number", quantity, text, c.name));
  if (!std::isfinite(*v))
    fail_at(source, line, fmt::format("{} '{}' (column '{}') is not finite", quantity, text, c.name));
  return *v * c.si;
}

void read_row(const Header& h, const std::vector<std::string_view>& fields, const std::string& source, std::size_t line,
              TextureExport& e) {
  if (fields.size() != h.fields)
    fail_at(source, line,
            fmt::format("{} fields, but the header (line {}) names {} columns", fields.size(), h.line, h.fields));
  e.force.push_back(field_value(fields[static_cast<std::size_t>(h.force.at)], h.force, "force", h.sep, source, line));
  e.travel.push_back(
      field_value(fields[static_cast<std::size_t>(h.travel.at)], h.travel, "travel", h.sep, source, line));
  e.line.push_back(line);
}

// ---- a replicate ----

// Every force above -tolerance x the largest: compression pushes, so a larger pull is a sign error or no
// compression test, not noise.
void check_forces(const TextureExport& d, const TextureOptions& o, std::size_t peak) {
  const double largest = d.force[peak];
  if (!(largest > 0.0))
    fail_in(d.path, fmt::format("no positive force (the largest is {:g} N, line {}): the force of a compression is "
                                "positive; check the sign of column '{}'",
                                largest, d.line[peak], d.force_column));
  for (std::size_t i = 0; i < d.force.size(); ++i)
    if (d.force[i] < -o.negative_force_tolerance * largest)
      fail_at(d.path, d.line[i],
              fmt::format("force {:g} N (column '{}') is below -{:g} times the largest force {:g} N (line {}): more "
                          "than noise (--negative-force-tolerance); the force of a compression is positive",
                          d.force[i], d.force_column, o.negative_force_tolerance, largest, d.line[peak]));
}

std::size_t contact_row(const TextureExport& d, const TextureOptions& o, std::size_t peak) {
  for (std::size_t i = 0; i < d.force.size(); ++i)
    if (d.force[i] >= o.trigger_force) return i;
  fail_in(d.path, fmt::format("the force never reaches the trigger force {:g} N (its largest is {:g} N, line {})",
                              o.trigger_force, d.force[peak], d.line[peak]));
}

// The grid from lo to hi: lo, the multiples of h between them, hi. A multiple within h / 100 of either end is left
// out, so that no two points are closer than the CSV's digits tell apart.
std::vector<double> grid(double lo, double hi, double h) {
  std::vector<double> g{lo};
  const double margin = h / 100.0;
  for (double k = std::floor(lo / h) + 1.0; k * h < hi - margin; ++k)
    if (k * h > lo + margin) g.push_back(k * h);
  g.push_back(hi);
  return g;
}

CurveBranch resampled(const CurveBranch& b, const std::vector<double>& strains, bool unloading) {
  CurveBranch out;
  for (double e : strains) out.push(e, branch_value(b, e, unloading));
  return out;
}

// The replicate whose branch ends lowest and highest (by end(curve)), for the range and its warning.
template <class End>
std::pair<std::size_t, std::size_t> extremes(const std::vector<Replicate>& r, End&& end) {
  std::size_t lo = 0, hi = 0;
  for (std::size_t k = 1; k < r.size(); ++k) {
    if (end(r[k]) < end(r[lo])) lo = k;
    if (end(r[k]) > end(r[hi])) hi = k;
  }
  return {lo, hi};
}

// Two arguments that name one file, or two files with the same bytes, would count one sample twice; an output
// that is an input would replace it.
void check_distinct_files(const std::vector<std::string>& files, const std::string& output) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (std::size_t a = 0; a < files.size(); ++a) {
    for (std::size_t b = a + 1; b < files.size(); ++b)
      if (files[a] == files[b] || fs::equivalent(files[a], files[b], ec))
        throw std::invalid_argument(
            fmt::format("{} is given twice (replicates {} and {}): each replicate is a sample of its own", files[b],
                        a + 1, b + 1));
    if (files[a] == output || fs::equivalent(files[a], output, ec))
      throw std::invalid_argument(
          fmt::format("the output {} is replicate {}'s export: give the curve a file of its own", output, a + 1));
  }
}

void check_distinct_contents(const std::vector<TextureExport>& data) {
  for (std::size_t a = 0; a < data.size(); ++a)
    for (std::size_t b = a + 1; b < data.size(); ++b)
      if (data[a].sha256 == data[b].sha256)
        throw std::invalid_argument(
            fmt::format("{} has the same bytes as {} (replicate {}): the same export twice, not two samples",
                        data[b].path, data[a].path, a + 1));
}

// A path on one comment line of the CSV: a line end in a file name would start a line of data.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = '?';
  return s;
}

}  // namespace

Fields<TextureOptions> texture_option_params() { return kOptions; }

TextureExport parse_texture_export(const std::string& text, const std::string& source, const TextureOptions& o) {
  TextureExport e;
  e.path = source;
  e.sha256 = sha256_hex(text);
  const std::vector<std::string_view> lines = text_lines(text);
  std::optional<Header> header;
  bool units_pending = false;      // the line after the header may be its units
  std::size_t last_text_line = 0;  // the last line before the data, for a header that is not recognised
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::size_t n = k + 1;
    if (header) {
      const std::vector<std::string_view> fields = split(lines[k], header->sep);
      if (all_empty(fields)) continue;
      if (units_pending) {
        units_pending = false;
        const bool units = units_line(fields);
        resolve_units(*header, units ? &fields : nullptr, source, units ? n : header->line);
        if (units) continue;
      }
      read_row(*header, fields, source, n, e);
      continue;
    }
    const char sep = separator(lines[k]);
    const std::vector<std::string_view> fields = split(lines[k], sep);
    if (all_empty(fields)) continue;
    if ((header = find_header(fields, sep, o, source, n))) {
      units_pending = true;
      e.header_line = n, e.force_column = header->force.name, e.travel_column = header->travel.name;
      continue;
    }
    if (to_double(fields[0], sep)) {
      const std::string before =
          last_text_line == 0
              ? "no line before it names the columns"
              : fmt::format("line {}, '{}', has {}", last_text_line, lines[last_text_line - 1],
                            not_a_header(split(lines[last_text_line - 1], separator(lines[last_text_line - 1])), o,
                                         source, last_text_line));
      fail_at(source, n, fmt::format("a row of numbers before the header ({}); {}", before, accepted_names()));
    }
    last_text_line = n;
  }
  if (!header) fail_in(source, fmt::format("no header line and no data ({})", accepted_names()));
  if (e.force.size() < 2)
    fail_at(source, lines.size(),
            fmt::format("{} data row(s) after the header (line {}): a curve needs at least 2", e.force.size(),
                        e.header_line));
  return e;
}

TextureExport read_texture_export(const std::string& path, const TextureOptions& o) {
  if (std::filesystem::is_directory(path)) fail_in(path, "is a folder, not a texture-analyser export");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_in(path, fmt::format("cannot open: {}", std::strerror(errno)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail_in(path, fmt::format("cannot read: {}", std::strerror(errno)));
  return parse_texture_export(buffer.str(), path, o);
}

Replicate replicate_curve(const TextureExport& d, const TextureOptions& o) {
  const auto first = d.force.begin();
  const std::size_t peak = static_cast<std::size_t>(std::max_element(first, d.force.end()) - first);
  check_forces(d, o, peak);
  const std::size_t contact = contact_row(d, o, peak);
  const auto travel0 = d.travel.begin();
  const std::size_t turn = static_cast<std::size_t>(std::max_element(travel0 + contact, d.travel.end()) - travel0);
  if (!(d.travel[turn] > d.travel[contact]))
    fail_at(d.path, d.line[contact],
            fmt::format("the travel (column '{}') never increases after the contact on this line: no loading (a "
                        "crosshead position that decreases in compression is not a travel)",
                        d.travel_column));
  const auto strain = [&](std::size_t i) { return (d.travel[i] - d.travel[contact]) / o.height; };
  if (!(strain(turn) < 1.0))
    fail_at(d.path, d.line[turn],
            fmt::format("travel {:g} mm from the contact (line {}) is a strain of {:g}, not below 1: check the height "
                        "and the travel's unit (column '{}')",
                        (d.travel[turn] - d.travel[contact]) * 1e3, d.line[contact], strain(turn), d.travel_column));
  const double area = std::numbers::pi * o.diameter * o.diameter / 4.0;
  Replicate r;
  r.path = d.path;
  r.contact_line = d.line[contact], r.turn_line = d.line[turn];
  for (std::size_t i = contact; i <= turn; ++i)
    if (r.curve.load.empty() || strain(i) > r.curve.load.strain.back()) r.curve.load.push(strain(i), d.force[i] / area);
  if (o.loading_only) return r;
  for (std::size_t i = turn; i < d.force.size(); ++i)
    if (r.curve.unload.empty() || strain(i) < r.curve.unload.strain.back())
      r.curve.unload.push(strain(i), d.force[i] / area);
  if (r.curve.unload.size() < 2)
    fail_at(d.path, d.line[turn],
            fmt::format("the travel (column '{}') never turns: it is largest on this line and does not decrease "
                        "after it (the last row is line {}), so the file holds no unloading; give --loading-only for "
                        "a curve of the loading branch alone",
                        d.travel_column, d.line.back()));
  return r;
}

TextureCurve average_replicates(const std::vector<Replicate>& r, const TextureOptions& o) {
  if (r.empty()) throw std::invalid_argument("no replicates to average");
  const double h = o.strain_spacing;
  TextureCurve out;
  const auto top_of = [](const Replicate& x) { return x.curve.load.strain.back(); };
  const auto [low, high] = extremes(r, top_of);
  const double top = top_of(r[low]);
  if (top_of(r[high]) - top > h)
    out.warnings.push_back(
        fmt::format("the replicates reach largest strains from {:.4g} ({}) to {:.4g} ({}): the "
                    "curve ends at {:.4g}, the largest strain all of them reach",
                    top, r[low].path, top_of(r[high]), r[high].path, top));
  if (!(top > h))
    throw std::invalid_argument(
        fmt::format("the largest strain all replicates reach, {:.4g} ({}), is not above the "
                    "grid's spacing {:g}: give a finer --strain-spacing",
                    top, r[low].path, h));
  const std::vector<double> load_grid = grid(0.0, top, h);
  std::vector<double> unload_grid;
  if (!o.loading_only) {
    const auto bottom_of = [](const Replicate& x) { return std::max(0.0, x.curve.unload.strain.back()); };
    const auto [deep, shallow] = extremes(r, bottom_of);
    const double bottom = bottom_of(r[shallow]);
    if (bottom - bottom_of(r[deep]) > h)
      out.warnings.push_back(
          fmt::format("the replicates unload to strains from {:.4g} ({}) to {:.4g} ({}): the "
                      "unloading branch ends at {:.4g}, where all of them return",
                      bottom_of(r[deep]), r[deep].path, bottom, r[shallow].path, bottom));
    if (!(bottom < top - h / 100.0))
      throw std::invalid_argument(
          fmt::format("the unloading branches share no strain range: {} unloads only to "
                      "{:.4g}, and {} reaches only {:.4g}",
                      r[shallow].path, bottom, r[low].path, top));
    unload_grid = grid(bottom, top, h);
    std::reverse(unload_grid.begin(), unload_grid.end());
  }
  std::vector<Curve> on_grid;
  for (const Replicate& x : r)
    on_grid.push_back({resampled(x.curve.load, load_grid, false), resampled(x.curve.unload, unload_grid, true)});
  out.curve = average_curves(on_grid);
  if (r.size() == 1)
    out.warnings.push_back(
        fmt::format("one replicate ({}): its stress_std_MPa is 0, a single sample has no spread", r.front().path));
  return out;
}

std::string texture_curve_csv(const TextureCurve& c, const std::vector<TextureExport>& sources,
                              const TextureOptions& o) {
  const auto value = [](std::string_view key, double si) {
    return fmt::format("{} = {}", key, toml_value(declared(texture_option_params(), key), si));
  };
  std::vector<std::string> header = {
      fmt::format("Measured curve: mean and sample standard deviation of the stress over {} replicate sample(s), "
                  "from texture-analyser exports (aerobpm {} curve-from-texture).",
                  sources.size(), AEROBPM_VERSION),
      "stress: force / (pi diameter^2 / 4); strain: travel from the contact / height; contact: the first row whose "
      "force reaches trigger_force_N",
      fmt::format("samples = {}", sources.size()),
      value("diameter_mm", o.diameter),
      value("height_mm", o.height),
      value("strain_spacing", o.strain_spacing),
      value("trigger_force_N", o.trigger_force),
  };
  if (o.density > 0.0) header.push_back(value("density_kg_m3", o.density));
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const TextureExport& s = sources[k];
    header.push_back(fmt::format("source_{} = {}", k + 1, one_line(s.path)));
    header.push_back(fmt::format("source_{}_sha256 = {}", k + 1, s.sha256));
    header.push_back(fmt::format("source_{}_columns = force '{}', travel '{}' (header line {})", k + 1,
                                 one_line(s.force_column), one_line(s.travel_column), s.header_line));
  }
  header.push_back(
      "columns: strain [-], stress [MPa], standard deviation of stress over samples [MPa], branch "
      "(load|unload)");
  return curve_csv(c.curve, header);
}

TextureCurveResult curve_from_texture(const std::vector<std::string>& files, const std::string& output,
                                      const TextureOptions& o) {
  if (files.empty()) throw std::invalid_argument("no texture-analyser exports given");
  check_distinct_files(files, output);
  check_writable_folder(output, "the curve");
  std::vector<TextureExport> data;
  for (const std::string& f : files) data.push_back(read_texture_export(f, o));
  check_distinct_contents(data);
  TextureCurveResult r;
  for (const TextureExport& d : data) r.replicates.push_back(replicate_curve(d, o));
  r.curve = average_replicates(r.replicates, o);
  const std::string csv = texture_curve_csv(r.curve, data, o);
  // What is written is what the calibration reads: checked by its own reader before the file is replaced.
  parse_measured_curve(csv, output, o.loading_only ? RequiredBranches::loading : RequiredBranches::both);
  write_file_atomically(output, csv);
  return r;
}

}  // namespace aerobpm
