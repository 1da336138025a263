#include "kernel/list_drift.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace aerobpm {

void ListDrift::reset(std::span<const Vec3> x) {
  reference_.assign(x.begin(), x.end());
  const std::size_t n = reference_.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kSample - 1) / kSample);
  sample_.clear();
  for (std::size_t i = 0; i < n; i += stride) sample_.push_back(static_cast<std::uint32_t>(i));
  centre_.setZero();
  for (std::uint32_t i : sample_) centre_ += reference_[i];
  if (!sample_.empty()) centre_ /= double(sample_.size());
  Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : sample_) moments += (reference_[i] - centre_) * (reference_[i] - centre_).transpose();
  // A pseudo-inverse: a sample that spans fewer than three directions (a layer, a line) fits no stretch across
  // them, which is as rigorous (any A is) and keeps A finite.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  Eigen::Vector3d inv = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (lambda[k] > 1e-9 * lambda.maxCoeff()) inv[k] = 1.0 / lambda[k];
  inverse_moments_ = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  a_.setZero(), b_.setZero(), a_norm_ = 0.0;
}

void ListDrift::fit(std::span<const Vec3> x) {
  if (sample_.empty()) return;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();  // sum u (x0 - c)^T
  for (std::uint32_t i : sample_) {
    const Vec3 u = x[i] - reference_[i];
    mean += u;
    cross += u * (reference_[i] - centre_).transpose();
  }
  // Least squares: b = mean u (the sample's x0 - c sum to zero), A = cross * moments^-1.
  b_ = mean / double(sample_.size());
  a_ = cross * inverse_moments_;
  a_norm_ = a_.norm();
}

bool ListDrift::holds(double max_displacement2, double max_residual2, double margin, double r_max) const {
  if (4.0 * max_displacement2 <= margin * margin) return true;  // the plain test (A = 0)
  const double reach = 2.0 * r_max + margin;  // the closest a left-out pair was at the build, at most
  return 2.0 * std::sqrt(max_residual2) + a_norm_ * reach <= margin;
}

}  // namespace aerobpm
