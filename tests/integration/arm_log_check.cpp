// Test helper for the multi-process tests: scans the ARM_STATUS messages of an LCM log and
// checks every joint stayed within the URDF's position limits (plus 1e-3 rad) and its |q̇| within
// the URDF velocity limit. Prints the count, the closest approach to a position limit and the
// largest |q̇| / limit per joint; exit 0 when neither limit was exceeded (speed: by more than 0.5 %).
//   arm_log_check LOG URDF [WATCHDOG_S COMMANDER]
// With WATCHDOG_S: also that the arm never tracked a plan more than WATCHDOG_S (wall seconds,
// by the log's receive times, plus one status period of slack) after the last sign of life of
// COMMANDER (its HEARTBEAT or a TRAJECTORY) on the arm's bus: no stale plan past the watchdog.
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include <phri/arm_status_t.hpp>
#include <phri/heartbeat_t.hpp>

#include <phri/robot/robot_model.hpp>

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: %s LOG URDF [WATCHDOG_S COMMANDER]\n", argv[0]);
    return 2;
  }
  lcm::LogFile log(argv[1], "r");
  if (!log.good()) return 2;
  const phri::RobotModel robot = phri::RobotModel::fromUrdfFile(argv[2]);
  const bool watch = argc == 5;
  const double watchdog = watch ? std::atof(argv[3]) : 0.0;
  const std::string commander = watch ? argv[4] : "";
  long statuses = 0, tracking = 0;
  double worst = -1e9;        // rad beyond a limit (negative: margin left)
  double stalest = 0.0;       // s from the commander's last sign of life to a tracking status
  int64_t last_alive = -1;    // log µs
  std::vector<double> speed(robot.dof(), 0.0);  // largest |q̇| / velocity limit per joint
  std::string fastest_sample;  // what the arm was doing when a joint was fastest past its limit
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel == "TRAJECTORY") last_alive = event->timestamp;
    if (event->channel == "HEARTBEAT") {
      phri::heartbeat_t beat;
      if (beat.decode(event->data, 0, event->datalen) >= 0 && beat.name == commander &&
          beat.state != phri::heartbeat_t::STATE_STOPPING) {
        last_alive = event->timestamp;
      }
    }
    if (event->channel != "ARM_STATUS") continue;
    phri::arm_status_t msg;
    if (msg.decode(event->data, 0, event->datalen) < 0 || msg.num_joints != robot.dof()) continue;
    ++statuses;
    for (int j = 0; j < robot.dof(); ++j) {
      const phri::JointLimits& l = robot.movableJoint(j).limits;
      const double s = l.velocity > 0.0 ? std::abs(msg.dq[j]) / l.velocity : 0.0;
      if (s > speed[j] && s > 1.0) {
        fastest_sample = "joint " + std::to_string(j + 1) + " at utime " + std::to_string(msg.utime) + ": tau_external " +
                         std::to_string(msg.tau_external[j]) + " N·m, limited bits " + std::to_string(msg.limited) +
                         ", mode " + std::to_string(msg.mode);
      }
      speed[j] = std::max(speed[j], s);
      if (!l.has_position_limits) continue;
      worst = std::max({worst, msg.q[j] - l.upper, l.lower - msg.q[j]});
    }
    if (watch && msg.mode == phri::arm_status_t::MODE_TRACKING) {
      ++tracking;
      if (last_alive >= 0) stalest = std::max(stalest, 1e-6 * static_cast<double>(event->timestamp - last_alive));
    }
  }
  std::printf("%ld statuses, closest approach to a limit %.4f rad (positive: beyond)\nmax |dq| / velocity limit:", statuses, worst);
  for (double s : speed) std::printf(" %.4f", s);
  std::printf("\n");
  if (!fastest_sample.empty()) std::printf("fastest past its limit: %s\n", fastest_sample.c_str());
  const double fastest = speed.empty() ? 0.0 : *std::max_element(speed.begin(), speed.end());
  // The driver never commands more than 0.999 × the limit (DriverCore's governor, unit-tested);
  // a person's push on the wrist can carry a joint a little past it (1.0017 × seen on joint 7):
  // measured speed may exceed the limit by 0.5 % at most.
  bool ok = statuses > 0 && worst <= 1e-3 && fastest <= 1.005;
  if (watch) {
    std::printf("%ld tracking, at most %.3f s after %s's last sign of life (watchdog %.3f s)\n", tracking, stalest,
                commander.c_str(), watchdog);
    ok = ok && tracking > 0 && stalest <= watchdog + 0.25;
  }
  return ok ? 0 : 1;
}
