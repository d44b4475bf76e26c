// Tilting-rotary table kinematics (common/machine/kinematics.h): inverse then forward gives
// the pose back, the nearer of the two solutions, the rotary axis held near vertical, unwrapped
// over full turns and kept within its limits.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <optional>
#include <random>

#include "kinematics.h"
#include "post_fixtures.h"

using namespace isolayer;
using namespace isolayer::machine;
using namespace isolayer::test;
using Vec3 = Eigen::Vector3d;

TEST(Kinematics, InverseThenForwardGivesThePoseBackOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (TableKind kind : {TableKind::BC, TableKind::AC})
    for (int direction : {1, -1}) {
      MachineOptions m = table_machine(kind);
      m.tilt_direction = direction;
      m.rotary_direction = -direction;
      std::optional<JointPose> previous;
      for (int i = 0; i < 500; ++i) {
        const ToolPose pose{Vec3(200 * u(rng) - 100, 200 * u(rng) - 100, 100 * u(rng)),
                            axis_at((2 + 88 * u(rng)) * kDeg, 2 * kPi * u(rng))};
        const InverseResult r = inverse_kinematics(pose, previous, m);
        ASSERT_TRUE(r.joints) << r.problem;
        EXPECT_FALSE(r.singular);
        EXPECT_GE(r.joints->tilt, m.tilt_min);
        EXPECT_LE(r.joints->tilt, m.tilt_max);
        const ToolPose back = forward_kinematics(*r.joints, m);
        EXPECT_LT((back.tip - pose.tip).norm(), 1e-9);
        EXPECT_LT(angle_between(back.axis, pose.axis), 1e-12);
        previous = r.joints;
      }
    }
}

TEST(Kinematics, OfTheTwoSolutionsTheNearerOneIsTaken) {
  const MachineOptions m = table_machine(TableKind::BC);
  const ToolPose pose{Vec3(10, 0, 5), axis_at(30 * kDeg, 0.3)};
  // The B-C solutions are (B, C) = (-30°, -0.3) and (30°, π - 0.3).
  JointPose near_negative;
  near_negative.tilt = -25 * kDeg;
  near_negative.rotary = -0.2;
  JointPose near_positive;
  near_positive.tilt = 25 * kDeg;
  near_positive.rotary = kPi - 0.2;
  const auto a = inverse_kinematics(pose, near_negative, m), b = inverse_kinematics(pose, near_positive, m);
  ASSERT_TRUE(a.joints && b.joints);
  EXPECT_NEAR(a.joints->tilt, -30 * kDeg, 1e-12);
  EXPECT_NEAR(b.joints->tilt, 30 * kDeg, 1e-12);
  // Half a turn of the table apart, both giving the same pose.
  EXPECT_NEAR(a.joints->rotary, -0.3, 1e-12);
  EXPECT_NEAR(b.joints->rotary, kPi - 0.3, 1e-12);
  EXPECT_LT((forward_kinematics(*a.joints, m).tip - forward_kinematics(*b.joints, m).tip).norm(), 1e-9);
}

TEST(Kinematics, NearVerticalTheRotaryAxisIsHeld) {
  for (TableKind kind : {TableKind::BC, TableKind::AC}) {
    const MachineOptions m = table_machine(kind);
    JointPose previous;
    previous.rotary = 1.234;
    previous.tilt = 0.01;
    for (double tilt_deg : {0.0, 0.2, 0.5, 0.99})
      for (double azimuth : {0.0, 1.0, 2.5, 4.0}) {
        const ToolPose pose{Vec3(20, -10, 3), axis_at(tilt_deg * kDeg, azimuth)};
        const InverseResult r = inverse_kinematics(pose, previous, m);
        ASSERT_TRUE(r.joints);
        EXPECT_TRUE(r.singular);
        EXPECT_EQ(r.joints->rotary, previous.rotary) << "held";
        const ToolPose back = forward_kinematics(*r.joints, m);
        EXPECT_LT((back.tip - pose.tip).norm(), 1e-9) << "the tip stays exact";
        EXPECT_LE(angle_between(back.axis, pose.axis), tilt_deg * kDeg + 1e-12) << "the axis within its tilt";
      }
    // Just outside the zone the axis is exact again.
    const InverseResult r = inverse_kinematics({Vec3(1, 2, 3), axis_at(1.01 * kDeg, 2.0)}, previous, m);
    ASSERT_TRUE(r.joints);
    EXPECT_FALSE(r.singular);
    EXPECT_LT(angle_between(forward_kinematics(*r.joints, m).axis, axis_at(1.01 * kDeg, 2.0)), 1e-12);
  }
}

TEST(Kinematics, RotaryAxisStaysContinuousOverFullTurns) {
  for (TableKind kind : {TableKind::BC, TableKind::AC}) {
    const MachineOptions m = table_machine(kind);
    std::optional<JointPose> previous;
    double first = 0, last = 0;
    for (int i = 0; i <= 720; ++i) {  // two full turns of the axis about Z, 1° apart
      const InverseResult r = inverse_kinematics({Vec3(5, 5, 5), axis_at(40 * kDeg, i * kDeg)}, previous, m);
      ASSERT_TRUE(r.joints);
      if (previous) {
        EXPECT_NEAR(r.joints->rotary - previous->rotary, -kDeg, 1e-9) << "step " << i;
        EXPECT_NEAR(r.joints->tilt, previous->tilt, 1e-9) << "the tilt keeps its sign";
      } else {
        first = r.joints->rotary;
      }
      last = r.joints->rotary;
      previous = r.joints;
    }
    EXPECT_NEAR(first - last, 4 * kPi, 1e-9) << "two turns unwrapped, no jump of 360°";
  }
}

TEST(Kinematics, RotaryLimitsPickTheTurnInsideThem) {
  MachineOptions m = table_machine(TableKind::BC);
  m.rotary_min = -kPi;
  m.rotary_max = kPi;
  std::optional<JointPose> previous;
  for (int i = 0; i <= 400; i += 5) {
    const InverseResult r = inverse_kinematics({Vec3(5, 5, 5), axis_at(40 * kDeg, i * kDeg)}, previous, m);
    ASSERT_TRUE(r.joints);
    EXPECT_GE(r.joints->rotary, -kPi);
    EXPECT_LE(r.joints->rotary, kPi);
    previous = r.joints;
  }
}
