#pragma once
// When a neighbour list has to be rebuilt. A list built with a margin s (every pair closer than r_i + r_j + s)
// holds every touching pair as long as no pair's distance has shrunk by s since the build. The plain test, every
// particle within s/2 of where it was at the build, rebuilds whenever the fastest particle has moved s/2: in a
// compression that is each s/2 of the punch's travel, although neighbours move almost together.
//
// This test takes a common affine motion out first. Write each displacement since the build as
// u_i = A (x0_i - c) + b + e_i, for any matrix A and vectors b, c. Then the distance of any pair is at least
// (1 - |A|) |x0_j - x0_i| - |e_i| - |e_j| (|A| the Frobenius norm, a bound on the spectral one), and a pair left out
// of the list (|x0_j - x0_i| >= r_i + r_j + s) cannot touch while
//     2 max_i |e_i| + |A| (2 r_max + s) <= s.
// Any A keeps this rigorous; a least-squares fit to the displacements of a sample of the particles makes it keep
// lists long (|A| is then about the strain since the build, and e_i the non-affine part of the motion). With A = 0
// it is the plain test.
#include <cstdint>
#include <span>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {

class ListDrift {
 public:
  // At a build: the particles' positions the displacements are measured from, and a sample of at most kSample.
  void reset(std::span<const Vec3> x);
  // A and b fitted to the sample's displacements to x. Serial and in a fixed order: the same on any thread count.
  void fit(std::span<const Vec3> x);
  // |u_i|^2 and |e_i|^2 of particle i at x.
  double displacement2(std::size_t i, const Vec3& x) const { return (x - reference_[i]).squaredNorm(); }
  double residual2(std::size_t i, const Vec3& x) const {
    return ((x - reference_[i]) - (a_ * (reference_[i] - centre_) + b_)).squaredNorm();
  }
  // Whether a list of margin s still holds every touching pair, by either test, given the largest |u_i|^2 and
  // |e_i|^2 over the particles and the largest particle radius.
  bool holds(double max_displacement2, double max_residual2, double margin, double r_max) const;

  static constexpr std::size_t kSample = 256;  // enough for 12 unknowns; a fit costs ~2 us

 private:
  std::vector<Vec3> reference_;
  std::vector<std::uint32_t> sample_;
  Vec3 centre_ = Vec3::Zero();
  Eigen::Matrix3d inverse_moments_ = Eigen::Matrix3d::Zero();  // (sum (x0 - c)(x0 - c)^T)^-1 over the sample
  Eigen::Matrix3d a_ = Eigen::Matrix3d::Zero();
  Vec3 b_ = Vec3::Zero();
  double a_norm_ = 0.0;
};

}  // namespace aerobpm
