#pragma once
// The one vector type of the kernel: a 3-vector of doubles (Eigen, unaligned, no heap).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aerobpm {
using Vec3 = Eigen::Vector3d;
}  // namespace aerobpm
