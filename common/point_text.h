#pragma once
// A point as messages name it: "(x, y, z)" in mm, std::to_string's six decimals.
#include <Eigen/Core>
#include <string>

namespace isolayer {

inline std::string point_text(const Eigen::Vector3d& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
}

}  // namespace isolayer
