#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Eigenvalues>
#include <random>

#include <phri/dynamics/rnea.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/bullet_arm.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

// One revolute joint about y carrying a point-like mass m at distance L along the link's x axis.
const char* kPendulum = R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base"/>
  <link name="bob">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/><child link="bob"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/>
  </joint>
</robot>)";

TEST(InverseDynamics, PendulumMatchesTheHandDerivation) {
  const RobotModel robot = RobotModel::fromUrdfString(kPendulum, "pendulum");
  InverseDynamics id(robot);
  const double m = 2.0, L = 0.5, g = 9.81, iyy = 0.003;
  for (double q : {-1.0, 0.0, 0.4, 2.5}) {
    Eigen::VectorXd qv(1), dq(1), ddq(1);
    qv << q;
    dq << 1.3;  // a rotation about a principal axis adds no torque
    ddq << -0.7;
    // The x axis turns to (cos q, 0, −sin q): gravity's moment about +y is +mgL cos q.
    const double expected = (iyy + m * L * L) * ddq[0] - m * g * L * std::cos(q);
    EXPECT_NEAR(id.compute(qv, dq, ddq)[0], expected, 1e-12) << "q " << q;
    EXPECT_NEAR(id.gravityTorque(qv)[0], -m * g * L * std::cos(q), 1e-12);
  }
}

TEST(InverseDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  InverseDynamics id(robot);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd mass = id.massMatrix(test::randomConfiguration(robot, rng));
    EXPECT_LT((mass - mass.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(mass).eigenvalues().minCoeff(), 0.0);
  }
}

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

// Forward dynamics (Bullet's articulated-body algorithm) inverts our inverse dynamics: with
// τ = RNEA(q, q̇, q̈), one semi-implicit Euler step changes q̇ by q̈·dt.
TEST(InverseDynamics, AgreesWithBulletForwardDynamics) {
  for (const std::string& urdf : {test::jacoUrdf(), test::planarUrdf()}) {
    const RobotModel robot = RobotModel::fromUrdfFile(urdf);
    BulletArmOptions options;
    options.damping = Eigen::VectorXd::Zero(robot.dof());
    options.friction = Eigen::VectorXd::Zero(robot.dof());
    options.joint_limits = false;
    BulletArm arm(robot, options);
    InverseDynamics id(robot);
    std::mt19937 rng(7);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(robot, rng);
      Eigen::VectorXd dq(robot.dof()), ddq(robot.dof());
      for (int i = 0; i < robot.dof(); ++i) {
        dq[i] = 0.5 * normal(rng);
        ddq[i] = 2.0 * normal(rng);
      }
      arm.setState(q, dq);
      const double dt = 1e-6;
      arm.step(dt, id.compute(q, dq, ddq));
      const Eigen::VectorXd measured = (arm.dq() - dq) / dt;
      EXPECT_LT((measured - ddq).cwiseAbs().maxCoeff(), 1e-3 * (1.0 + ddq.cwiseAbs().maxCoeff()))
          << urdf << "\nmeasured " << measured.transpose() << "\nwanted   " << ddq.transpose();
    }
  }
}

}  // namespace
}  // namespace phri
