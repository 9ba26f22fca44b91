// The Bullet model of the arm: link poses, damping and friction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/bullet_arm.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

using test::kPendulum;

// Bullet's link poses must be the model's forward kinematics: checks every frame conversion
// (centre-of-mass frames, principal axes, joint sense) of the btMultiBody construction.
TEST(BulletArm, LinkPosesMatchForwardKinematics) {
  for (const std::string& urdf : {test::jacoUrdf(), test::planarUrdf()}) {
    const RobotModel robot = RobotModel::fromUrdfFile(urdf);
    BulletArm arm(robot, {});
    ForwardKinematics fk(robot);
    std::mt19937 rng(5);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(robot, rng);
      arm.setState(q, Eigen::VectorXd::Zero(robot.dof()));
      fk.update(q);
      EXPECT_LT((arm.q() - q).norm(), 1e-12);
      for (int l = 0; l < robot.numLinks(); ++l) {
        const Eigen::Isometry3d a = arm.linkPose(l), b = fk.linkPose(l);
        EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9) << urdf << " link " << l;
        EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9) << urdf << " link " << l;
      }
    }
  }
}

// Bullet ignores btMultibodyLink damping and friction: BulletArm applies them as torques.
TEST(BulletArm, AppliesConfiguredDampingAndFriction) {
  const RobotModel robot = RobotModel::fromUrdfString(kPendulum, "pendulum");
  BulletArmOptions options;
  options.gravity.setZero();
  options.damping = Eigen::VectorXd::Constant(1, 0.2);
  options.friction = Eigen::VectorXd::Zero(1);
  {
    BulletArm arm(robot, options);
    for (int i = 0; i < 20000; ++i) arm.step(1e-3, Eigen::VectorXd::Constant(1, 0.1));
    EXPECT_NEAR(arm.dq()[0], 0.1 / 0.2, 1e-3);  // terminal speed τ/d
  }
  options.damping.setZero();
  options.friction = Eigen::VectorXd::Constant(1, 0.3);
  {
    BulletArm arm(robot, options);
    for (int i = 0; i < 2000; ++i) arm.step(1e-3, Eigen::VectorXd::Constant(1, 0.2));
    EXPECT_LT(std::abs(arm.dq()[0]), 0.05);  // below breakaway: only the smoothing band creeps
  }
  {
    BulletArm arm(robot, options);
    for (int i = 0; i < 2000; ++i) arm.step(1e-3, Eigen::VectorXd::Constant(1, 0.6));
    // Above it: accelerates at (τ − f)/I, I = 0.003 + 2·0.5².
    // (tanh smoothing lets a little more through while |q̇| < ε: hence 5%.)
    EXPECT_NEAR(arm.dq()[0], 2.0 * (0.6 - 0.3) / 0.503, 0.06);
  }
}

}  // namespace
}  // namespace phri
