// Test helper (restart.sh, bad_messages.sh, end_to_end.sh): scans the ARM_STATUS messages of an
// LCM log and checks every joint stayed within the URDF's position limits (plus 1e-3 rad) and
// its |q̇| within the URDF velocity limit. Prints the count, the closest approach to a position
// limit and the largest |q̇| / limit per joint; exit 0 when neither limit was exceeded.
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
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
  double worst = -1e9;  // rad beyond a limit (negative: margin left)
  std::vector<double> speed(robot.dof(), 0.0);  // largest |q̇| / velocity limit per joint
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel != "ARM_STATUS") continue;
    phri::arm_status_t msg;
    if (msg.decode(event->data, 0, event->datalen) < 0 || msg.num_joints != robot.dof()) continue;
    ++statuses;
    for (int j = 0; j < robot.dof(); ++j) {
      const phri::JointLimits& l = robot.movableJoint(j).limits;
      if (l.velocity > 0.0) speed[j] = std::max(speed[j], std::abs(msg.dq[j]) / l.velocity);
      if (!l.has_position_limits) continue;
      worst = std::max({worst, msg.q[j] - l.upper, l.lower - msg.q[j]});
    }
  }
  std::printf("%ld statuses, closest approach to a limit %.4f rad (positive: beyond)\nmax |dq| / velocity limit:", statuses, worst);
  for (double s : speed) std::printf(" %.4f", s);
  const double fastest = speed.empty() ? 0.0 : *std::max_element(speed.begin(), speed.end());
  std::printf("\n");
  return statuses > 0 && worst <= 1e-3 && fastest <= 1.0 ? 0 : 1;
}
