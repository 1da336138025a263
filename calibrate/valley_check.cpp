#include "calibrate/valley_check.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "calibrate/nlopt_call.hpp"

namespace aerobpm {

namespace {
// One side: parameter k held at x_k (1 + move), the others v (relative, around the valley point u0) minimised.
struct SideSearch {
  const ValleyRequest& r;
  const CostFunction& cost;
  std::vector<double> u0;  // the valley point in relative coordinates
  ValleySide side;

  std::vector<double> point(const std::vector<double>& v) const {
    std::vector<double> p(r.x.size());
    for (std::size_t j = 0, i = 0; j < p.size(); ++j) p[j] = r.x[j] * (1.0 + u0[j] + (j == r.k ? 0.0 : v[i++]));
    return p;
  }

  double operator()(const std::vector<double>& v) {
    const std::vector<double> p = point(v);
    const double c = cost(p);
    ++side.runs;
    if (c < side.cost) side.cost = c, side.point = p;
    return c;
  }
};

// The box in relative coordinates: u_j = value / x_j - 1 (x_j may be negative).
std::pair<double, double> relative_bounds(const ValleyRequest& r, std::size_t j) {
  const double a = r.lower[j] / r.x[j] - 1.0, b = r.upper[j] / r.x[j] - 1.0;
  return {std::min(a, b), std::max(a, b)};
}

void minimise_others(SideSearch& s) {
  const ValleyRequest& r = s.r;
  const std::size_t m = r.x.size() - 1;
  std::vector<double> v(m, 0.0), lo, hi, step;
  for (std::size_t j = 0; j < r.x.size(); ++j) {
    if (j == r.k) continue;
    const auto [a, b] = relative_bounds(r, j);
    lo.push_back(a - s.u0[j]), hi.push_back(b - s.u0[j]);
    // As far as the cost lets this parameter move alone: a narrow valley's cross-section needs small steps.
    const double w = r.intervals[j].conditional_half_width;
    step.push_back(std::clamp(std::isfinite(w) ? w : r.design_step, 1e-3, r.design_step));
  }
  nlopt::opt opt(nlopt::LN_NELDERMEAD, unsigned(m));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_initial_step(step);
  opt.set_stopval(r.best + r.threshold);
  opt.set_maxeval(r.runs_per_side);
  NloptCall call(opt, [&s](const std::vector<double>& u) { return s(u); });
  double f = 0.0;
  try {
    call.optimize(opt, v, f);
  } catch (const nlopt::roundoff_limited&) {  // what it found stands
  }
}
}  // namespace

ValleyCheck check_valley(const ValleyRequest& r, const CostFunction& cost) {
  ValleyCheck out;
  const ParameterInterval& iv = r.intervals[r.k];
  const auto [lo_k, hi_k] = relative_bounds(r, r.k);
  if (-r.move < lo_k || r.move > hi_k) return out;  // the box cuts the profile: nothing to check
  for (double sign : {-1.0, 1.0}) {
    SideSearch s{r, cost, std::vector<double>(r.x.size(), 0.0), {}};
    s.side.move = sign * r.move;
    s.side.cost = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      const auto [lo, hi] = relative_bounds(r, j);
      s.u0[j] = j == r.k ? s.side.move : std::clamp(s.side.move * iv.profile_direction[j], lo, hi);
    }
    if (r.x.size() == 1)
      s(std::vector<double>{});
    else
      minimise_others(s);
    s.side.within = s.side.cost <= r.best + r.threshold;
    out.sides.push_back(std::move(s.side));
  }
  return out;
}

}  // namespace aerobpm
