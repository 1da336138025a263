#include "calibrate/power_law.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "io/text.hpp"

namespace aerobpm {

double PowerLaw::modulus_MPa(double rho) const { return std::exp(a + b * std::log(rho)); }
double PowerLaw::ratio(double rho, double rho_ref) const { return std::pow(rho / rho_ref, b); }

PowerLaw fit_power_law(const std::vector<double>& rho, const std::vector<double>& e) {
  if (rho.size() != e.size()) throw std::invalid_argument("power law: density and modulus counts differ");
  const double n = double(rho.size());
  if (rho.size() < 3) throw std::invalid_argument("power law: need at least 3 (density, modulus) points");
  double sx = 0, sy = 0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    if (!(rho[k] > 0.0) || !(e[k] > 0.0))
      throw std::invalid_argument(fmt::format("power law: point {} has a non-positive density or modulus", k + 1));
    sx += std::log(rho[k]), sy += std::log(e[k]);
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const double dx = std::log(rho[k]) - mx, dy = std::log(e[k]) - my;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("power law: all densities are equal");
  PowerLaw p;
  p.points = rho.size();
  p.b = sxy / sxx;
  p.a = my - p.b * mx;
  // Residuals summed directly: syy - b sxy cancels catastrophically when the points lie on the law.
  double ssr = 0.0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const double r = std::log(e[k]) - (p.a + p.b * std::log(rho[k]));
    ssr += r * r;
  }
  const double s2 = rho.size() > 2 ? ssr / (n - 2.0) : 0.0;
  p.se_b = std::sqrt(s2 / sxx);
  p.se_a = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  p.r2 = syy > 0.0 ? 1.0 - ssr / syy : 1.0;
  return p;
}

DensityModulusData parse_density_modulus(const std::string& text, const std::string& source) {
  DensityModulusData d;
  std::stringstream in(text);
  std::string line;
  int col_rho = -1, col_e = -1, col_group = -1;
  std::size_t ncols = 0, n = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) {
      const auto b = c.find_first_not_of(" \t\r"), e = c.find_last_not_of(" \t\r");
      out.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto cells = split(line);
    if (col_rho < 0) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (cells[k] == "density_kg_m3") col_rho = int(k);
        if (cells[k] == "youngs_modulus_MPa") col_e = int(k);
        if (cells[k] == "concentration_g_L") col_group = int(k);
      }
      if (col_rho < 0 || col_e < 0)
        throw std::runtime_error(fmt::format("{}:{}: expected a header with columns density_kg_m3 and "
                                             "youngs_modulus_MPa, found '{}'", source, n, line));
      ncols = cells.size();
      continue;
    }
    if (cells.size() != ncols)
      throw std::runtime_error(fmt::format("{}:{}: expected {} columns, found {}", source, n, ncols, cells.size()));
    auto num = [&](int c, const char* what) {
      const std::optional<double> v = whole_number(cells[c]);
      if (!v || !std::isfinite(*v) || *v <= 0.0)
        throw std::runtime_error(fmt::format("{}:{}: {} '{}' is not a positive number", source, n, what, cells[c]));
      return *v;
    };
    d.density.push_back(num(col_rho, "density_kg_m3"));
    d.modulus_MPa.push_back(num(col_e, "youngs_modulus_MPa"));
    d.group.push_back(col_group >= 0 ? cells[col_group] : "");
  }
  if (col_rho < 0) throw std::runtime_error(fmt::format("{}: no header line found", source));
  return d;
}

DensityModulusData read_density_modulus(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::stringstream s;
  s << f.rdbuf();
  return parse_density_modulus(s.str(), path);
}

}  // namespace aerobpm
