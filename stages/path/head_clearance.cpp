#include "head_clearance.h"

#include <cmath>

namespace isolayer::path {

using Vec3 = Eigen::Vector3d;

// The obstacles of one pose: the plate, then the surfaces within the head's reach.
class HeadClearance::Near final : public machine::Obstacles {
 public:
  Near(const std::vector<const part::TriangleHierarchy*>& near, const machine::BuildPlate& plate)
      : near_(near), plate_(plate) {}
  HeadHit within(const Vec3& c, double radius) const override {
    if (plate_.distance(c) < radius) return HeadHit::plate;
    const double r2 = radius * radius;
    for (const part::TriangleHierarchy* t : near_)
      if (t->box().squaredExteriorDistance(c) < r2 && t->any_within(c, radius)) return HeadHit::material;
    return HeadHit::none;
  }

 private:
  const std::vector<const part::TriangleHierarchy*>& near_;
  const machine::BuildPlate& plate_;
};

HeadClearance::HeadClearance(std::vector<const part::TriangleHierarchy*> before, const machine::HeadChecker& checker,
                             const machine::BuildPlate& plate)
    : before_(std::move(before)), checker_(&checker), plate_(plate) {}

HeadHit HeadClearance::check(const Vec3& tip, const Vec3& axis) const {
  // The printed surfaces within reach of any point of the head (a ball about the tip).
  const double reach2 = checker_->reach() * checker_->reach();
  near_.clear();
  for (const part::TriangleHierarchy* t : before_)
    if (t->box().squaredExteriorDistance(tip) < reach2) near_.push_back(t);
  return checker_->check({tip, axis.normalized()}, Near(near_, plate_), &queries_);
}

}  // namespace isolayer::path
