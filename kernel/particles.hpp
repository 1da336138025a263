#pragma once
// Particle state as a structure of arrays: one std::vector per quantity, indexed by particle.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {

struct Particles {
  // Geometry and material (constant during a run).
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inertia;         // kg m^2, solid sphere 2/5 m r^2
  std::vector<double> youngs_modulus;  // Pa, for Hertz-Mindlin contacts
  std::vector<double> poisson;         // -
  // Prescribed (kinematic) particles keep their velocity; forces on them are still computed.
  std::vector<std::uint8_t> prescribed;
  // Dynamic state.
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total of the last force evaluation
  std::vector<Vec3> moment;            // N m

  std::size_t size() const { return radius.size(); }

  // Appends a solid sphere at rest; returns its index.
  std::size_t add(const Vec3& x, double r, double density, double youngs_modulus_pa, double poisson_ratio);
  void reserve(std::size_t n);
  // Reorders every array by new_index = order[k] -> position k.
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace aerobpm
