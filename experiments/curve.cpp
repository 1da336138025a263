#include "experiments/curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerobpm {

namespace {
// Adds mean and standard deviation over the branches to `out` for the first n points.
void average_branch(const std::vector<const CurveBranch*>& branches, std::size_t n, CurveBranch& out) {
  const double k = static_cast<double>(branches.size());
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0, sum2 = 0.0;
    for (const auto* b : branches) sum += b->stress[i];
    const double mean = sum / k;
    for (const auto* b : branches) sum2 += (b->stress[i] - mean) * (b->stress[i] - mean);
    out.push(branches.front()->strain[i], mean, branches.size() > 1 ? std::sqrt(sum2 / (k - 1.0)) : 0.0);
  }
}
}  // namespace

Curve average_curves(const std::vector<Curve>& curves) {
  if (curves.empty()) throw std::invalid_argument("average_curves: no curves");
  std::vector<const CurveBranch*> load, unload;
  std::size_t n_load = curves[0].load.size(), n_unload = curves[0].unload.size();
  for (const auto& c : curves) {
    load.push_back(&c.load), unload.push_back(&c.unload);
    n_load = std::min(n_load, c.load.size());
    n_unload = std::min(n_unload, c.unload.size());
    for (std::size_t i = 0; i < std::min(c.load.size(), curves[0].load.size()); ++i)
      if (c.load.strain[i] != curves[0].load.strain[i])
        throw std::invalid_argument("average_curves: the loading branches have different strain grids");
  }
  Curve out;
  average_branch(load, n_load, out.load);
  average_branch(unload, n_unload, out.unload);
  return out;
}

std::string curve_csv(const Curve& c, const std::vector<std::string>& header, const CurveColumns& col) {
  std::string s;
  for (const auto& h : header) s += "# " + h + "\n";
  s += fmt::format("{},{},{},branch\n", col.x, col.y, col.y_std);
  auto rows = [&](const CurveBranch& b, const char* name) {
    for (std::size_t i = 0; i < b.size(); ++i)
      s += fmt::format("{:.8g},{:.8g},{:.8g},{}\n", b.strain[i] * col.x_scale, b.stress[i] * col.y_scale,
                       b.stress_std[i] * col.y_scale, name);
  };
  rows(c.load, "load");
  rows(c.unload, "unload");
  return s;
}

void StrainGridAverager::add(double from, double to, double value) {
  const double mid = 0.5 * (from + to);
  const long k = std::lround(mid / spacing_);
  if (k < 0) return;
  const auto idx = static_cast<std::size_t>(k);
  if (idx >= weight_.size()) weighted_.resize(idx + 1, 0.0), weight_.resize(idx + 1, 0.0);
  const double w = std::abs(to - from);
  weighted_[idx] += value * w;
  weight_[idx] += w;
}

CurveBranch StrainGridAverager::branch(bool descending) const {
  CurveBranch b;
  const std::size_t n = weight_.size();
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t k = descending ? n - 1 - t : t;
    if (weight_[k] > 0.0) b.push(k * spacing_, weighted_[k] / weight_[k]);
  }
  return b;
}

}  // namespace aerobpm
