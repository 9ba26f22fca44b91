#include <gtest/gtest.h>

#include <random>

#include <phri/robot/forward_kinematics.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

// An independent derivation of the JACO's link-7 pose: the published joint origins of
// docs/reference.md composed with hand-written elementary rotations (no urdfdom, no Eigen AngleAxis).
Eigen::Matrix3d rotX(double a) { Eigen::Matrix3d r; r << 1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a); return r; }
Eigen::Matrix3d rotY(double a) { Eigen::Matrix3d r; r << cos(a), 0, sin(a), 0, 1, 0, -sin(a), 0, cos(a); return r; }
Eigen::Matrix3d rotZ(double a) { Eigen::Matrix3d r; r << cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1; return r; }

Eigen::Matrix4d jacoLink7ByHand(const Eigen::VectorXd& q) {
  const double pi = M_PI;
  const double xyz[7][3] = {{0, 0, 0.15675}, {0, 0.0016, -0.11875}, {0, -0.205, 0}, {0, 0, -0.205},
                            {0, 0.2073, -0.0114}, {0, 0, -0.10375}, {0, 0.10375, 0}};
  const double rpy[7][3] = {{0, pi, 0}, {-pi / 2, 0, pi}, {-pi / 2, 0, 0}, {pi / 2, 0, pi},
                            {-pi / 2, 0, pi}, {pi / 2, 0, pi}, {-pi / 2, 0, pi}};
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
    step.topLeftCorner<3, 3>() = rotZ(rpy[i][2]) * rotY(rpy[i][1]) * rotX(rpy[i][0]) * rotZ(q[i]);
    step.topRightCorner<3, 1>() << xyz[i][0], xyz[i][1], xyz[i][2];
    t = t * step;
  }
  return t;
}

TEST(ForwardKinematics, JacoLink7MatchesAnIndependentDerivation) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  ForwardKinematics fk(robot);
  const int link7 = robot.linkIndex("j2s7s300_link_7");
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(robot, rng);
    fk.update(q);
    EXPECT_LT((fk.linkPose(link7).matrix() - jacoLink7ByHand(q)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ForwardKinematics, JacoReproducesTheAuthorsStartAndGoalPoses) {
  // docs/reference.md: the authors' start and goal put link 7 at these published points.
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  ForwardKinematics fk(robot);
  const int link7 = robot.linkIndex("j2s7s300_link_7");
  Eigen::VectorXd start(7), goal(7);
  start << 1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245;
  goal << 3.6792, 1.7733, 0.2094, 2.0019, 3.8781, 4.2953, 5.6200;
  fk.update(start);
  EXPECT_LT((fk.linkPose(link7).translation() - Eigen::Vector3d(-0.008, 0.084, 0.926)).cwiseAbs().maxCoeff(), 1e-3);
  fk.update(goal);
  EXPECT_LT((fk.linkPose(link7).translation() - Eigen::Vector3d(-0.465, 0.290, 0.695)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ForwardKinematics, JacoCandlePoseIsUpright) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  ForwardKinematics fk(robot);
  fk.update(Eigen::VectorXd::Constant(7, M_PI));
  const Eigen::Vector3d tip = fk.linkPose(robot.linkIndex("j2s7s300_end_effector")).translation();
  // Every link stacked along z: base 0.15675 + 0.11875 + 0.205 + 0.205 + 0.2073 + 0.10375 + 0.10375 + 0.16.
  EXPECT_NEAR(tip.z(), 0.15675 + 0.11875 + 0.205 + 0.205 + 0.2073 + 0.10375 + 0.10375 + 0.16, 1e-9);
  EXPECT_LT(tip.head<2>().norm(), 0.02);
}

TEST(ForwardKinematics, PlanarArmMatchesItsClosedForm) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::planarUrdf());
  ForwardKinematics fk(robot);
  const int tool = robot.linkIndex("tool");
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(robot, rng);
    fk.update(q);
    const double reach = 0.4 + q[2] + 0.1;
    const Eigen::Vector3d in_upper(0.5 + reach * std::cos(q[1]), 0.0, -reach * std::sin(q[1]));
    const Eigen::Vector3d expected = rotZ(q[0]) * in_upper + Eigen::Vector3d(0, 0, 0.1);
    EXPECT_LT((fk.linkPose(tool).translation() - expected).norm(), 1e-12);
    EXPECT_LT((fk.linkPose(tool).linear() - rotZ(q[0]) * rotY(q[1])).cwiseAbs().maxCoeff(), 1e-12);
  }
}

/// Central finite differences of a point's position and of its link's rotation.
Jacobian numericalJacobian(const RobotModel& robot, int link, const Eigen::Vector3d& point, const Eigen::VectorXd& q) {
  const double h = 1e-6;
  ForwardKinematics fk(robot);
  Jacobian numeric(6, robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    fk.update(qp);
    const Eigen::Isometry3d plus = fk.linkPose(link);
    fk.update(qm);
    const Eigen::Isometry3d minus = fk.linkPose(link);
    numeric.col(j).head<3>() = (plus * point - minus * point) / (2 * h);
    fk.update(q);
    const Eigen::Matrix3d skew = (plus.linear() - minus.linear()) / (2 * h) * fk.linkPose(link).linear().transpose();
    numeric.col(j).tail<3>() << skew(2, 1), skew(0, 2), skew(1, 0);
  }
  return numeric;
}

void checkJacobians(const std::string& urdf, unsigned seed) {
  const RobotModel robot = RobotModel::fromUrdfFile(urdf);
  ForwardKinematics fk(robot);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-0.1, 0.1);
  std::uniform_int_distribution<int> pick_link(1, robot.numLinks() - 1);
  double worst = 0.0;
  Jacobian analytic;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(robot, rng);
    const int link = pick_link(rng);
    const Eigen::Vector3d point(offset(rng), offset(rng), offset(rng));
    fk.update(q);
    fk.pointJacobian(link, point, analytic);
    worst = std::max(worst, (analytic - numericalJacobian(robot, link, point, q)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-6) << urdf;
}

TEST(ForwardKinematics, JacoJacobiansMatchFiniteDifferencesAt100Configurations) { checkJacobians(test::jacoUrdf(), 3); }
TEST(ForwardKinematics, PlanarArmJacobiansMatchFiniteDifferences) { checkJacobians(test::planarUrdf(), 4); }

}  // namespace
}  // namespace phri
