#include <gtest/gtest.h>

#include <phri/robot/robot_model.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(RobotModel, LoadsTheJacoChainWithItsLimits) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  EXPECT_EQ(robot.name(), "j2s7s300");
  ASSERT_EQ(robot.dof(), 7);
  const auto names = robot.movableJointNames();
  for (int i = 0; i < 7; ++i) EXPECT_EQ(names[i], "j2s7s300_joint_" + std::to_string(i + 1));
  // Kinova's limits in this URDF's convention (docs/reference.md); odd joints continuous.
  EXPECT_EQ(robot.movableJoint(0).type, JointType::kContinuous);
  EXPECT_EQ(robot.movableJoint(1).type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(robot.movableJoint(1).limits.lower, 0.820);
  EXPECT_DOUBLE_EQ(robot.movableJoint(1).limits.upper, 5.463);
  EXPECT_DOUBLE_EQ(robot.movableJoint(5).limits.lower, 1.134);
  EXPECT_NEAR(robot.movableJoint(0).limits.velocity, 36.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(robot.movableJoint(6).limits.velocity, 48.0 * M_PI / 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(robot.movableJoint(1).limits.effort, 80.0);
  const Link& hand = robot.link(robot.linkIndex("j2s7s300_link_7"));
  EXPECT_DOUBLE_EQ(hand.inertia.mass, 0.99);
  EXPECT_FALSE(hand.collisions.empty());
  double total_mass = 0.0;
  for (const Link& link : robot.links()) total_mass += link.inertia.mass;
  EXPECT_NEAR(total_mass, 0.468 + 0.748 + 2 * 0.845 + 0.676 + 2 * 0.463 + 0.99, 1e-12);
}

// Limited joints are moved inside their limits; continuous ones (odd joints) are left alone.
TEST(RobotModel, ClampsAConfigurationIntoThePositionLimits) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 3.0);
  q[0] = 20.0;    // continuous
  q[1] = 0.80;    // below 0.820
  q[5] = 5.30;    // above joint 6's upper limit
  const Eigen::VectorXd inside = robot.clampToPositionLimits(q);
  EXPECT_EQ(inside[0], 20.0);
  EXPECT_EQ(inside[1], robot.movableJoint(1).limits.lower);
  EXPECT_EQ(inside[5], robot.movableJoint(5).limits.upper);
  EXPECT_EQ(inside[2], 3.0);
}

TEST(RobotModel, LoadsANonJacoArmWithPrismaticAndFixedJoints) {
  const RobotModel robot = RobotModel::fromUrdfFile(test::planarUrdf());
  ASSERT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.movableJoint(2).type, JointType::kPrismatic);
  EXPECT_EQ(robot.numLinks(), 5);
  EXPECT_EQ(robot.movableAncestors(robot.linkIndex("tool")).size(), 3u);
  EXPECT_TRUE(robot.adjacent(robot.linkIndex("upper"), robot.linkIndex("fore")));
  EXPECT_FALSE(robot.adjacent(robot.linkIndex("upper"), robot.linkIndex("slider")));
  const Link& fore = robot.link(robot.linkIndex("fore"));
  ASSERT_EQ(fore.collisions.size(), 1u);
  EXPECT_EQ(fore.collisions[0].kind, CollisionShape::Kind::kBox);
  EXPECT_DOUBLE_EQ(fore.collisions[0].box_size.x(), 0.4);
}

void expectInputError(const std::string& xml, const std::string& fragment) {
  try {
    RobotModel::fromUrdfString(xml, "bad.urdf");
    FAIL() << "no error for URDF expected to fail with '" << fragment << "'";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.urdf: ", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  }
}

TEST(RobotModel, RejectsMalformedUrdfsWithOneLineNamingTheProblem) {
  expectInputError("<robot name='x'><link name='a'>", "malformed URDF");
  expectInputError("not xml at all", "malformed URDF");
  expectInputError(
      "<robot name='x'><link name='a'/><link name='b'><collision><geometry><mesh filename='m.stl'/>"
      "</geometry></collision></link><joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
      "</joint></robot>",
      "mesh");
  expectInputError(
      "<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='revolute'>"
      "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/><limit lower='1' upper='-1' velocity='1' effort='1'/>"
      "</joint></robot>",
      "lower limit above upper");
  // Two movable branches: not a serial chain.
  expectInputError(
      "<robot name='x'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j1' type='continuous'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint>"
      "<joint name='j2' type='continuous'><parent link='a'/><child link='c'/><axis xyz='0 0 1'/></joint>"
      "</robot>",
      "serial chain");
}

TEST(RobotModel, MissingFileIsNamed) {
  try {
    RobotModel::fromUrdfFile("/nonexistent/arm.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/arm.urdf: cannot open URDF file");
  }
}

}  // namespace
}  // namespace phri
