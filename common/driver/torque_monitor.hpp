#pragma once
/// @file
/// Turns the arm's external joint torques into physical-interaction events.

#include <Eigen/Core>
#include <optional>
#include <string>

#include <phri/messages/arm.hpp>
#include <phri/messages/interaction.hpp>
#include <phri/util/schema.hpp>
#include <phri/util/utime_gate.hpp>

namespace phri {

struct TorqueMonitorConfig {
  /// |u_i| above threshold_i on any joint is a push, N·m (docs/reference.md: the authors' values).
  Eigen::VectorXd thresholds = (Eigen::VectorXd(7) << 4.0, 5.0, 3.0, 4.0, 1.5, 1.5, 1.5).finished();
  /// Sensor bias to remove, N·m; empty: measured as the mean of the first `bias_samples`
  /// samples taken while the arm is still.
  Eigen::VectorXd bias;
  int bias_samples = 50;
  double still_velocity = 0.02;  ///< rad/s: "still" means every |q̇_i| below this
  int start_samples = 1;         ///< consecutive samples above threshold that start a push
  /// Hysteresis: a push ends after `end_samples` consecutive samples with every |u_i| below
  /// release_fraction · threshold_i.
  double release_fraction = 0.6;
  int end_samples = 10;

  /// The keys of deploy/config/torque_monitor.yaml (util/schema.hpp); `bias: measure` is empty.
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("thresholds", thresholds, required() & nonEmpty() & positive());
    v("bias", bias, orWord("measure"));
    v.require(bias.size() == 0 || bias.size() == thresholds.size(), "bias",
              "expected " + std::to_string(thresholds.size()) + " numbers (one per threshold), got " +
                  std::to_string(bias.size()));
    v("bias_samples", bias_samples, atLeast(1));
    v("still_velocity", still_velocity, positive());
    v("start_samples", start_samples, atLeast(1));
    v("end_samples", end_samples, atLeast(1));
    v("release_fraction", release_fraction, positive() & atMost(1.0));
  }
};

/// Detects pushes in a stream of ARM_STATUS samples (Bobu et al. 2018 and the authors' code: a
/// push is any joint's bias-free external torque above its threshold while a trajectory runs).
/// A debounce of `start_samples` and a hysteresis band with `end_samples` keep one physical
/// push one event: start, ongoing on every following sample, end. A push in progress when the
/// trajectory stops ends there. Decisions use sample utimes only, so replays reproduce them.
class TorqueMonitor {
 public:
  /// Throws InputError when sizes are inconsistent or a parameter is out of range.
  TorqueMonitor(int dof, TorqueMonitorConfig config);

  struct Result {
    std::optional<InteractionEvent> event;
    std::optional<std::string> dropped;  ///< why the sample was ignored (state untouched)
  };
  /// Consumes one sample.
  Result process(const ArmStatus& status);

  bool biasReady() const { return bias_ready_; }
  const Eigen::VectorXd& bias() const { return bias_; }
  bool inPush() const { return active_; }
  const TorqueMonitorConfig& config() const { return config_; }

 private:
  std::optional<std::string> check(const ArmStatus& status) const;
  InteractionEvent makeEvent(const ArmStatus& status, const Eigen::VectorXd& u, InteractionEvent::Phase phase) const;

  int dof_;
  TorqueMonitorConfig config_;
  Eigen::VectorXd bias_, bias_sum_;
  int bias_count_ = 0;
  bool bias_ready_ = false;
  UtimeGate clock_;
  bool active_ = false;
  int above_ = 0, below_ = 0;
  int64_t seq_ = 0;
  int64_t plan_id_ = -1;
  double trajectory_time_ = 0.0;
};

}  // namespace phri
