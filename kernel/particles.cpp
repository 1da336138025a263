#include "kernel/particles.hpp"

#include <numbers>

namespace aerobpm {

std::size_t Particles::add(const Vec3& x, double r, double density, double e, double nu) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  youngs_modulus.push_back(e);
  poisson.push_back(nu);
  prescribed.push_back(0);
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  moment.push_back(Vec3::Zero());
  return radius.size() - 1;
}

void Particles::reserve(std::size_t n) {
  radius.reserve(n), mass.reserve(n), inertia.reserve(n), youngs_modulus.reserve(n), poisson.reserve(n);
  prescribed.reserve(n), position.reserve(n), velocity.reserve(n), angular_velocity.reserve(n);
  force.reserve(n), moment.reserve(n);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  apply_order(radius, order), apply_order(mass, order), apply_order(inertia, order);
  apply_order(youngs_modulus, order), apply_order(poisson, order), apply_order(prescribed, order);
  apply_order(position, order), apply_order(velocity, order), apply_order(angular_velocity, order);
  apply_order(force, order), apply_order(moment, order);
}

}  // namespace aerobpm
