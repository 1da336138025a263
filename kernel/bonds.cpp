#include "kernel/bonds.hpp"

#include <numbers>
#include <utility>

namespace aerobpm {

std::size_t Bonds::add(std::uint32_t i, std::uint32_t j, double l0, double r, double e, double nu) {
  if (i > j) std::swap(i, j);
  first.push_back(i);
  second.push_back(j);
  length0.push_back(l0);
  radius.push_back(r);
  youngs_modulus.push_back(e);
  poisson.push_back(nu);
  status.push_back(BondStatus::intact);
  max_compression.push_back(0.0);
  tangential_force.push_back(Vec3::Zero());
  bending_moment.push_back(Vec3::Zero());
  torsion_moment.push_back(0.0);
  return first.size() - 1;
}

void Bonds::reserve(std::size_t n) {
  first.reserve(n), second.reserve(n), length0.reserve(n), radius.reserve(n);
  youngs_modulus.reserve(n), poisson.reserve(n), status.reserve(n), max_compression.reserve(n);
  tangential_force.reserve(n), bending_moment.reserve(n), torsion_moment.reserve(n);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void Bonds::permute(const std::vector<std::uint32_t>& order) {
  apply_order(first, order), apply_order(second, order), apply_order(length0, order);
  apply_order(radius, order), apply_order(youngs_modulus, order), apply_order(poisson, order);
  apply_order(status, order), apply_order(max_compression, order);
  apply_order(tangential_force, order), apply_order(bending_moment, order), apply_order(torsion_moment, order);
}

void Bonds::remap_particles(const std::vector<std::uint32_t>& new_of_old) {
  for (std::size_t b = 0; b < size(); ++b) {
    std::uint32_t i = new_of_old[first[b]], j = new_of_old[second[b]];
    if (i > j) {
      // Swapping the ends flips the sign convention of the stored beam state.
      std::swap(i, j);
      tangential_force[b] = -tangential_force[b];
      bending_moment[b] = -bending_moment[b];
    }
    first[b] = i;
    second[b] = j;
  }
}

BeamSection beam_section(double r) {
  const double a = std::numbers::pi * r * r;
  const double i = 0.25 * std::numbers::pi * r * r * r * r;
  return {a, i, 2.0 * i};
}

}  // namespace aerobpm
