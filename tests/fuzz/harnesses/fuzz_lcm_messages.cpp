// Every LCM message a phri service decodes, as the service gets it: the bytes of one datagram,
// decoded by the generated code exactly as lcm-cpp's typed subscription does (a negative
// status: dropped), then validated by the bus adapter (lcmio::fromLcm, an InputError when bad)
// and, for TRAJECTORY, offered to the driver's arm controller, whose refusal is a reason.
// The input is tried as every type: all but one fail on the 8-byte type hash at once, so one
// corpus of encoded messages of all types drives all of them.
#include <phri/beta_estimate_t.hpp>
#include <phri/estop_t.hpp>
#include <phri/feature_accept_t.hpp>
#include <phri/heartbeat_t.hpp>
#include <phri/misspecification_t.hpp>
#include <phri/theta_t.hpp>

#include <memory>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/driver/arm_controller.hpp>
#include <phri/robot/robot_model.hpp>
#include "fuzz_support.hpp"

namespace {

constexpr int kDof = 7;  // the shipped arm's (deploy/robots/j2s7s300.urdf)

const phri::RobotModel& arm() {
  static const phri::RobotModel model = phri::RobotModel::fromUrdfFile(PHRI_SOURCE_DIR "/deploy/robots/j2s7s300.urdf");
  return model;
}

/// Decodes `data` as `Message` as lcm-cpp does; false when the generated decoder refuses it.
template <class Message>
bool decode(const uint8_t* data, size_t size, Message& msg) {
  return msg.decode(data, 0, static_cast<int>(size)) >= 0;
}

/// Offered at a driver time of today's wall clock and at the plan's own start.
void offerToDriver(const phri::TimedPlan& plan) {
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(kDof);
  for (const int64_t now : {int64_t{1'766'000'000'000'000}, plan.start_utime}) {
    phri::ArmController controller(arm(), phri::ArmControllerConfig{});
    controller.reset(now, q);
    (void)controller.offerPlan(plan, now, q);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using phri::fuzz::expectOnlyInputError;
  namespace lcmio = phri::lcmio;
  if (phri::arm_status_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, kDof, "ARM_STATUS"); });
  }
  if (phri::trajectory_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { offerToDriver(lcmio::fromLcm(m, kDof, "TRAJECTORY")); });
  }
  if (phri::human_wrench_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, "HUMAN_WRENCH"); });
  }
  if (phri::interaction_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, kDof, "INTERACTION"); });
  }
  if (phri::estop_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, "ESTOP"); });
  }
  if (phri::beta_estimate_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, "BETA_ESTIMATE"); });
  }
  if (phri::theta_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, "THETA"); });
  }
  if (phri::misspecification_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, "MISSPECIFICATION"); });
  }
  if (phri::task_t m; decode(data, size, m)) {
    expectOnlyInputError([&] { lcmio::fromLcm(m, kDof, "TASK"); });
  }
  // Decoded and used as is by the services (a name compared, a feature name looked up).
  if (phri::heartbeat_t m; decode(data, size, m)) {
  }
  if (phri::feature_accept_t m; decode(data, size, m)) {
  }
  return 0;
}
