// Inverse dynamics (RNEA): by hand, the mass matrix, and against Bullet's forward dynamics.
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

using test::kPendulum;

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
