// Test helper for restart.sh: scans the ARM_STATUS messages of an LCM log and checks every
// joint stayed within the URDF's position limits (plus a tolerance). Prints the count and the
// largest excursion; exit 0 when none left the limits.
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <phri/arm_status_t.hpp>

#include <phri/robot/robot_model.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s LOG URDF\n", argv[0]);
    return 2;
  }
  lcm::LogFile log(argv[1], "r");
  if (!log.good()) return 2;
  const phri::RobotModel robot = phri::RobotModel::fromUrdfFile(argv[2]);
  long statuses = 0;
  double worst = 0.0;  // rad beyond a limit (negative: margin left)
  worst = -1e9;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel != "ARM_STATUS") continue;
    phri::arm_status_t msg;
    if (msg.decode(event->data, 0, event->datalen) < 0 || msg.num_joints != robot.dof()) continue;
    ++statuses;
    for (int j = 0; j < robot.dof(); ++j) {
      const phri::JointLimits& l = robot.movableJoint(j).limits;
      if (!l.has_position_limits) continue;
      worst = std::max({worst, msg.q[j] - l.upper, l.lower - msg.q[j]});
    }
  }
  std::printf("%ld statuses, closest approach to a limit %.4f rad (positive: beyond)\n", statuses, worst);
  return statuses > 0 && worst <= 1e-3 ? 0 : 1;
}
