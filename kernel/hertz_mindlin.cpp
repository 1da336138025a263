#include "kernel/hertz_mindlin.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

namespace aerobpm {

// In units where m* = 1, the Hertz constant (4/3) E* sqrt(R*) = 1 and the impact speed is 1, a damped Hertz
// collision is x'' = -x^(3/2) - eta sqrt(3/2) x^(1/4) x' (with the force clipped at zero), for any E*, R*, m*
// and speed. Integrate it with RK4 until the bodies separate; the exit speed is the restitution.
double hertz_restitution_for_damping(double eta) {
  if (eta < 0.0) throw std::invalid_argument("damping must be >= 0");
  const double c = eta * std::sqrt(1.5);
  auto accel = [c](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double f = -std::pow(x, 1.5) - c * std::pow(x, 0.25) * v;
    return f < 0.0 ? f : 0.0;  // clipped: the contact never pulls
  };
  double x = 0.0, v = 1.0;
  const double h = 2e-4;  // the undamped contact lasts ~3.2 time units
  for (int step = 0; step < 10'000'000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && step > 0) return -vn;  // separated: near x = 0 the force vanishes, so v is the exit speed
    x = xn, v = vn;
  }
  throw std::runtime_error("hertz_restitution_for_damping: the collision did not end");
}

namespace {
double solve_damping(double e) {
  // e(eta) decreases monotonically: bisect on eta in [0, hi].
  double lo = 0.0, hi = 1.0;
  while (hertz_restitution_for_damping(hi) > e) hi *= 2.0;
  for (int it = 0; it < 50 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution_for_damping(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

// Memoised: every scene asks for it, and solving takes a few hundred thousand RK4 steps.
double hertz_damping_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument(fmt::format("restitution {} not in (0, 1]", e));
  if (e == 1.0) return 0.0;
  static std::mutex mutex;
  static std::map<double, double> solved;
  std::lock_guard lock(mutex);
  auto it = solved.find(e);
  if (it == solved.end()) it = solved.emplace(e, solve_damping(e)).first;
  return it->second;
}

}  // namespace aerobpm
