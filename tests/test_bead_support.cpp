// The exact support test: a capped cone against a box by GJK (convex_intersection.h, bead_support.h),
// against analytic answers and against dense sampling of random pairs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "bead_support.h"
#include "verify.h"

using namespace isolayer::verify;

namespace {

constexpr double kTanHt = 1.118033988749895;  // tan(acos(1 / 1.5))

// The support region below a bead edge of thickness τ, with no tolerance.
CappedCone down_cone(const Eigen::Vector3d& apex, double tau) {
  return SupportCone{1.5, 0}.below(apex, -Eigen::Vector3d::UnitZ(), tau);
}

BeadBox box_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  BeadBox b;
  b.centre = centre;
  b.half = half;
  return b;
}

// A random orthonormal frame.
Eigen::Matrix3d random_frame(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace

// A bead beside a box one layer below: supported while its edge overhangs the box's edge by at
// most τ·tan(acos(1 / HT)), 0.559 mm for τ = 0.5 (Eq. 1), and not beyond.
TEST(BeadSupport, OverhangUpToTheHtLimitIsSupported) {
  const double tau = 0.5, limit = tau * kTanHt;
  const BeadBox below = box_at({0, 0, -0.25}, {5, 0.5, 0.25});  // top at z = 0, its edge at y = 0.5
  for (double over : {0.0, 0.3, limit - 1e-6}) EXPECT_TRUE(intersects(down_cone({0, 0.5 + over, tau}, tau), below)) << over;
  for (double over : {limit + 1e-6, 0.7, 2.0}) EXPECT_FALSE(intersects(down_cone({0, 0.5 + over, tau}, tau), below)) << over;
  // Straight down, material as far as HT·τ (δ_H ≤ 1.5 τ, Eq. 1) holds the edge, and not farther.
  EXPECT_TRUE(intersects(down_cone({0, 0, 0.74}, tau), below));
  EXPECT_FALSE(intersects(down_cone({0, 0, 0.76}, tau), below));
}

// Random capped cones and boxes: wherever a sample point of the box lies in the cone they
// intersect, and wherever GJK says they intersect, a sample of the box comes near the cone.
TEST(BeadSupport, ConeBoxTestMatchesDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.05, 1);
  int agree_hit = 0, agree_miss = 0;
  for (int trial = 0; trial < 400; ++trial) {
    CappedCone c;
    c.apex = Eigen::Vector3d(u(rng), u(rng), u(rng));
    c.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double half = 1.4 * pos(rng);
    c.cos_half = std::cos(half), c.sin_half = std::sin(half);
    c.radius = 1.5 * pos(rng);
    const Eigen::Matrix3d r = random_frame(rng);
    BeadBox b;
    b.centre = Eigen::Vector3d(u(rng), u(rng), u(rng));
    b.along = r.col(0), b.across = r.col(1), b.axis = r.col(2);
    b.half = Eigen::Vector3d(0.5 * pos(rng), 0.5 * pos(rng), 0.3 * pos(rng));
    const bool gjk = intersects(c, b);
    // Dense samples of the box; "near": a sample within 0.1 of the box's longest half-edge of
    // a point of the cone (a sample of the cone's own points, by its angle and radius).
    bool sampled = false, near = false;
    const double slack = 0.1 * b.half.maxCoeff();
    auto near_cone = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d d = p - c.apex;
      const double n = d.norm();
      if (n <= slack) return true;
      if (n > c.radius + slack) return false;
      // The angle beyond the half-angle, as a distance at this radius.
      const double angle = std::acos(std::clamp(d.dot(c.axis) / n, -1.0, 1.0)) - half;
      return angle <= 0 || n * std::sin(std::min(angle, 1.5707963267948966)) <= slack;
    };
    const int n = 24;
    for (int i = 0; i <= n && !sampled; ++i)
      for (int j = 0; j <= n && !sampled; ++j)
        for (int k = 0; k <= n && !sampled; ++k) {
          const Eigen::Vector3d p = b.centre + (2.0 * i / n - 1) * b.half[0] * b.along +
                                    (2.0 * j / n - 1) * b.half[1] * b.across + (2.0 * k / n - 1) * b.half[2] * b.axis;
          sampled = c.contains(p);
          near = near || near_cone(p);
        }
    if (sampled) {
      EXPECT_TRUE(gjk) << "trial " << trial;
      ++agree_hit;
    } else if (gjk) {
      EXPECT_TRUE(near) << "trial " << trial << ": GJK says they meet, but no sample comes near the cone";
    } else {
      ++agree_miss;
    }
  }
  EXPECT_GT(agree_hit, 40);
  EXPECT_GT(agree_miss, 40);
}

// The index answers as the pairwise test over the boxes printed before the limit.
TEST(BeadSupport, IndexMatchesTheBoxesBeforeTheLimit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 10), small(0.1, 0.6);
  std::vector<BeadBox> boxes;
  for (int s = 0; s < 300; ++s) {
    const Eigen::Matrix3d r = random_frame(rng);
    BeadBox b;
    b.centre = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
    b.along = r.col(0), b.across = r.col(1), b.axis = r.col(2);
    b.half = Eigen::Vector3d(small(rng), small(rng), 0.5 * small(rng));
    boxes.push_back(b);
  }
  const BeadBoxIndex index(boxes, 1.0, 1'000'000);
  for (int q = 0; q < 300; ++q) {
    const CappedCone c = down_cone(Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng) + 0.5), 0.6);
    const auto before = static_cast<std::int32_t>(q);
    bool brute = false;
    for (std::int32_t s = 0; s < before && !brute; ++s) brute = intersects(c, boxes[std::size_t(s)]);
    EXPECT_EQ(index.any_before(c, before), brute) << "query " << q;
  }
}
