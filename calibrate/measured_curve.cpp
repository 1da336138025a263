#include "calibrate/measured_curve.hpp"
#include "io/input_error.hpp"
#include "io/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>
#include <stdexcept>
#include <vector>

namespace aerobpm {

namespace {
// A curve file's columns: the abscissa, the value and its spread, with their factors to SI and the largest value.
struct Layout {
  CurveQuantity quantity;
  const char *x, *y, *y_std, *y_unit;
  double x_to_si, y_to_si, y_max;
};
constexpr std::array<Layout, 2> kLayouts{{
    {CurveQuantity::stress_strain, "strain", "stress_MPa", "stress_std_MPa", "MPa", 1.0, 1e6, 1e10},
    {CurveQuantity::force_displacement, "displacement_mm", "force_N", "force_std_N", "N", 1e-3, 1.0, 1e6},
}};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(trim(cell));
  return out;
}

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw InputFileError(fmt::format("{}:{}: {}", source, line, what));
}

double number(const std::string& cell, const std::string& column, const std::string& source, std::size_t line) {
  const std::optional<double> v = whole_number(cell);
  if (!v) fail(source, line, fmt::format("{} '{}' is not a number", column, cell));
  if (!std::isfinite(*v)) fail(source, line, fmt::format("{} '{}' is not finite", column, cell));
  return *v;
}
}  // namespace

std::optional<double> MeasuredCurve::number(const std::string& key) const {
  const auto it = metadata.find(key);
  if (it == metadata.end()) return std::nullopt;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

MeasuredCurve parse_measured_curve(const std::string& text, const std::string& source, RequiredBranches required) {
  MeasuredCurve m;
  m.path = source;
  // Spreadsheet programs often start a UTF-8 CSV with a byte-order mark; it is not part of the header.
  constexpr std::string_view bom = "\xEF\xBB\xBF";
  const std::string_view body = std::string_view(text).substr(text.starts_with(bom) ? bom.size() : 0);
  std::stringstream in{std::string(body)};
  std::string line;
  std::size_t n = 0;
  bool header = false, has_std = false;
  const Layout* l = nullptr;
  std::size_t last_line[2] = {0, 0};
  for (; std::getline(in, line);) {
    ++n;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const auto eq = t.find('=');
      if (eq != std::string::npos) m.metadata[trim(t.substr(1, eq - 1))] = trim(t.substr(eq + 1));
      continue;
    }
    const auto cells = split(t);
    if (!header) {
      const auto layout = std::find_if(kLayouts.begin(), kLayouts.end(), [&](const Layout& l) {
        return (cells.size() == 3 || cells.size() == 4) && cells[0] == l.x && cells[1] == l.y &&
               cells.back() == "branch" && (cells.size() == 3 || cells[2] == l.y_std);
      });
      if (layout == kLayouts.end())
        fail(source, n, fmt::format("expected the header 'strain,stress_MPa[,stress_std_MPa],branch' (compression) or "
                                    "'displacement_mm,force_N[,force_std_N],branch' (bending), found '{}'", t));
      l = &*layout;
      m.quantity = l->quantity;
      has_std = cells.size() == 4;
      header = true;
      continue;
    }
    if (cells.size() != (has_std ? 4u : 3u))
      fail(source, n, fmt::format("expected {} columns, found {}", has_std ? 4 : 3, cells.size()));
    const std::string& branch = cells.back();
    if (branch != "load" && branch != "unload")
      fail(source, n, fmt::format("branch '{}' is neither 'load' nor 'unload'", branch));
    const bool loading = branch == "load";
    const double strain = number(cells[0], l->x, source, n) * l->x_to_si;
    const double stress = number(cells[1], l->y, source, n) * l->y_to_si;
    const double sd = has_std ? number(cells[2], l->y_std, source, n) * l->y_to_si : 0.0;
    if (strain < 0.0) fail(source, n, fmt::format("negative {} {}", l->x, cells[0]));
    if (l->quantity == CurveQuantity::stress_strain && strain >= 1.0)
      fail(source, n, fmt::format("strain {} is not a compressive strain (below 1)", strain));
    // Far above any aerogel (and any solid), yet small enough that the areas of the cost stay finite.
    if (std::abs(stress) > l->y_max)
      fail(source, n, fmt::format("{} {} is outside [-{:g}, {:g}] {}", l->y, cells[1], l->y_max / l->y_to_si,
                                  l->y_max / l->y_to_si, l->y_unit));
    CurveBranch& b = loading ? m.curve.load : m.curve.unload;
    if (!b.empty()) {
      const double prev = b.strain.back();
      if (loading ? strain <= prev : strain >= prev)
        fail(source, n, fmt::format("strain {} after {} (line {}): the {} branch must be strictly {} in strain", strain,
                                    prev, last_line[loading ? 0 : 1], branch, loading ? "increasing" : "decreasing"));
    }
    last_line[loading ? 0 : 1] = n;
    b.push(strain, stress, sd);
  }
  if (!header)
    fail(source, n, "no header line 'strain,stress_MPa,stress_std_MPa,branch' (or 'displacement_mm,force_N,"
                    "force_std_N,branch') found");
  if (m.curve.load.size() < 2) fail(source, n, "the loading branch ('load' rows) is missing or has fewer than 2 points");
  if (required == RequiredBranches::both && m.curve.unload.size() < 2)
    fail(source, n, "the unloading branch ('unload' rows) is missing or has fewer than 2 points");
  if (std::all_of(m.curve.load.stress.begin(), m.curve.load.stress.end(), [](double v) { return v == 0.0; }))
    fail(source, n, fmt::format("every {} of the loading branch is zero: there is no curve to compare with",
                                m.quantity == CurveQuantity::stress_strain ? "stress" : "force"));
  return m;
}

MeasuredCurve read_measured_curve(const std::string& path, RequiredBranches required) {
  // A folder opens as a stream that reads nothing: said as it is, not as a file without a header.
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(fmt::format("{}: is a folder, not a curve file (give the CSV file of the measured curve)", path));
  std::ifstream f(path);
  if (!f) throw InputFileError(fmt::format("{}: cannot open the curve file", path));
  std::stringstream buf;
  buf << f.rdbuf();
  return parse_measured_curve(buf.str(), path, required);
}

}  // namespace aerobpm
