#pragma once
// Obstacles for the printhead's checks in tests (common/machine/printhead.h).
#include <Eigen/Core>

#include "printhead.h"

namespace isolayer::test {

// One point of material: what lies within r of c is it or nothing.
class PointObstacle final : public machine::Obstacles {
 public:
  explicit PointObstacle(const Eigen::Vector3d& p) : p_(p) {}
  machine::HeadHit within(const Eigen::Vector3d& c, double r) const override {
    return (c - p_).norm() < r ? machine::HeadHit::material : machine::HeadHit::none;
  }

 private:
  Eigen::Vector3d p_;
};

}  // namespace isolayer::test
