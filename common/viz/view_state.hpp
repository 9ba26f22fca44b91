#pragma once
/// @file
/// What phri-viz's page shows, kept from the decoded bus messages (no LCM here: the service
/// decodes and validates with bus/'s fromLcm first) and sent to the page as JSON frames: the arm
/// at its latest ARM_STATUS, the current plan and the executed path of the task's feature frame,
/// one arrow per push, θ̂ over time, β̂ and P(r = 1) per push, the misspecification monitor's
/// latest verdict, and each service's HEARTBEAT.
/// A page that connects gets snapshot(); after that the frames the on*() calls return.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <phri/features/trajectory_kinematics.hpp>
#include <phri/messages/arm.hpp>
#include <phri/messages/beta_estimate.hpp>
#include <phri/messages/heartbeat.hpp>
#include <phri/messages/interaction.hpp>
#include <phri/messages/misspecification.hpp>
#include <phri/messages/theta.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/schema.hpp>
#include <phri/util/utime_gate.hpp>

namespace phri::viz {

struct ViewOptions {
  double executed_spacing = 0.05;   ///< s of arm time between points of the executed path
  int max_executed_points = 20000;  ///< the oldest go first (at 0.05 s: 1000 s of motion)
  double plan_spacing = 0.1;        ///< s between the plan path's points
  int max_history = 2000;           ///< θ̂ changes, pushes and estimates kept for a new page

  template <class V>
  void visit(V& v) {
    v("executed_spacing", executed_spacing, schema::positive());
    v("max_executed_points", max_executed_points, schema::atLeast(2));
    v("plan_spacing", plan_spacing, schema::positive());
    v("max_history", max_history, schema::atLeast(1));
  }
};

class ViewState {
 public:
  using Frames = std::vector<nlohmann::json>;
  /// `task`'s robot, scene and feature frame; the task must outlive the state.
  ViewState(const Task& task, std::string urdf_url, ViewOptions options = {});

  /// Updates the arm and the executed path; the arm's frame waits for takeArmFrame() (the
  /// service throttles it). Statuses pass a UtimeGate, as in the other services: a repeat, an
  /// older or a far-future utime throws InputError (the service drops it); a new timeline the
  /// gate follows (a replay started again, a restarted driver) returns {"type": "reset"} and
  /// everything before it is forgotten.
  Frames onArmStatus(const ArmStatus& status);
  Frames onPlan(const TimedPlan& plan);
  /// One arrow per push (seq): at the feature frame, the force there that best explains u_H.
  /// A frame on the push's first sample and its end; in between the arrow keeps the peak.
  Frames onInteraction(const InteractionEvent& event);
  Frames onBeta(const BetaReport& report);
  /// A frame when θ̂'s seq is new (the learner republishes an unchanged θ̂).
  Frames onTheta(const ThetaState& theta);
  Frames onHeartbeat(const ServiceHeartbeat& heartbeat);
  /// The θ-learner's latest verdict: alarm, suggestion and the evidence per feature.
  Frames onMisspecification(const MisspecificationReport& report);

  /// True when an ARM_STATUS came after the last takeArmFrame().
  bool armPending() const { return arm_pending_; }
  /// {"type": "arm", ...}: the latest status and the executed points since the last one.
  nlohmann::json takeArmFrame();
  /// Everything a new page needs, as {"type": "snapshot", ...}.
  nlohmann::json snapshot() const;

  /// The feature frame's world position at `q` (phri's FK; what the page's arm must match).
  Eigen::Vector3d framePosition(const Eigen::VectorXd& q);

 private:
  void reset();
  nlohmann::json armJson() const;
  template <class T>
  void keep(std::deque<T>& history, T entry) const;

  const Task& task_;
  std::string urdf_url_;
  ViewOptions options_;
  TrajectoryKinematics kinematics_;
  UtimeGate clock_;
  std::optional<ArmStatus> arm_;
  bool arm_pending_ = false;
  std::vector<std::array<double, 3>> executed_;
  size_t executed_sent_ = 0;  // executed_ points already in an arm frame
  int64_t last_executed_utime_ = 0;
  nlohmann::json plan_;
  struct Push {
    nlohmann::json arrow;
    double peak = -1.0;  // |u_H| of the sample the arrow shows
  };
  std::map<int64_t, Push> pushes_;
  std::deque<nlohmann::json> estimates_, thetas_;
  int64_t theta_seq_ = -1;
  std::map<std::string, nlohmann::json> health_;
  nlohmann::json misspecification_;
};

}  // namespace phri::viz
