#include <phri/viz/view_state.hpp>

#include <Eigen/QR>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri::viz {
namespace {

using nlohmann::json;

json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
json point(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

json sceneJson(const Task& task, const std::string& urdf_url) {
  json objects = json::array();
  for (const SceneObject& o : task.scene.objects) {
    const Eigen::Quaterniond r(o.pose.rotation());
    objects.push_back({{"name", o.name},
                       {"shape", shapeName(o.shape)},
                       {"position", point(o.pose.translation())},
                       {"quaternion", {r.x(), r.y(), r.z(), r.w()}},  // three.js order
                       {"half_extents", point(o.half_extents)},
                       {"radius", o.radius},
                       {"length", o.length},
                       {"collision", o.collision}});
  }
  json features = json::array();
  for (const auto& f : task.features) features.push_back(f->name());
  return {{"urdf", urdf_url},
          {"joint_names", task.robot->movableJointNames()},
          {"feature_frame", task.robot->link(task.frame.link).name},
          {"features", features},
          {"objects", objects}};
}

}  // namespace

ViewState::ViewState(const Task& task, std::string urdf_url, ViewOptions options)
    : task_(task), urdf_url_(std::move(urdf_url)), options_(options), kinematics_(*task.robot, task.frame) {
  schema::check(options_, "viz view options");
}

Eigen::Vector3d ViewState::framePosition(const Eigen::VectorXd& q) { return kinematics_.at(q, false).position; }

void ViewState::reset() {
  arm_.reset();
  arm_pending_ = false;
  executed_.clear();
  executed_sent_ = 0;
  last_executed_utime_ = 0;
  plan_ = nullptr;
  pushes_.clear();
  estimates_.clear();
  thetas_.clear();
  theta_seq_ = -1;
  health_.clear();
  misspecification_ = nullptr;
}

template <class T>
void ViewState::keep(std::deque<T>& history, T entry) const {
  history.push_back(std::move(entry));
  while (static_cast<int>(history.size()) > options_.max_history) history.pop_front();
}

ViewState::Frames ViewState::onArmStatus(const ArmStatus& status) {
  Frames frames;
  if (const auto why = clock_.admit(status.utime)) throw InputError("utime " + std::to_string(status.utime), *why);
  if (clock_.jumped()) {
    reset();
    frames.push_back({{"type", "reset"}, {"utime", status.utime}});
  }
  if (executed_.empty() || static_cast<double>(status.utime - last_executed_utime_) >= 1e6 * options_.executed_spacing) {
    const Eigen::Vector3d p = framePosition(status.q);
    executed_.push_back({p.x(), p.y(), p.z()});
    last_executed_utime_ = status.utime;
    if (static_cast<int>(executed_.size()) > options_.max_executed_points) {
      // Halve rather than drop one at a time, so trimming costs O(1) per point on average.
      const size_t cut = executed_.size() / 2;
      executed_.erase(executed_.begin(), executed_.begin() + static_cast<long>(cut));
      executed_sent_ = executed_sent_ > cut ? executed_sent_ - cut : 0;
    }
  }
  arm_ = status;
  arm_pending_ = true;
  return frames;
}

json ViewState::armJson() const {
  if (!arm_) return nullptr;
  return {{"utime", arm_->utime},
          {"seq", arm_->seq},
          {"q", vec(arm_->q)},
          {"mode", toString(arm_->mode)},
          {"reason", arm_->reason},
          {"plan_id", arm_->plan_id},
          {"trajectory_time", arm_->trajectory_time}};
}

json ViewState::takeArmFrame() {
  json tail = json::array();
  for (size_t i = executed_sent_; i < executed_.size(); ++i) tail.push_back(executed_[i]);
  executed_sent_ = executed_.size();
  arm_pending_ = false;
  return {{"type", "arm"}, {"arm", armJson()}, {"executed", tail}};
}

ViewState::Frames ViewState::onPlan(const TimedPlan& plan) {
  // The planner sends its current plan again every second; the page has it already.
  if (plan_.is_object() && plan_.value("plan_id", int64_t{-1}) == plan.plan_id) return {};
  const Trajectory& t = plan.trajectory;
  json path = json::array();
  const double begin = t.times[0], end = t.times[t.numWaypoints() - 1];
  const int steps = std::max(1, static_cast<int>(std::ceil((end - begin) / options_.plan_spacing)));
  for (int i = 0; i <= steps; ++i) path.push_back(point(framePosition(t.positionAt(begin + (end - begin) * i / steps))));
  plan_ = {{"plan_id", plan.plan_id}, {"start_utime", plan.start_utime}, {"duration", end - begin}, {"path", path}};
  return {{{"type", "plan"}, {"plan", plan_}}};
}

ViewState::Frames ViewState::onInteraction(const InteractionEvent& event) {
  Push& push = pushes_[event.seq];
  const double norm = event.u_h.norm();
  const bool fresh = push.peak < 0.0, end = event.phase == InteractionEvent::Phase::kEnd;
  if (norm > push.peak) {
    // The force at the feature frame whose joint torques Jᵀf come closest to u_H (least squares).
    const FrameSample sample = kinematics_.at(event.q, true);
    const Eigen::Matrix3Xd linear = sample.jacobian.topRows<3>();
    const Eigen::Vector3d force = linear.transpose().colPivHouseholderQr().solve(event.u_h);
    push.peak = norm;
    push.arrow = {{"seq", event.seq},          {"utime", event.utime}, {"plan_id", event.plan_id},
                  {"origin", point(sample.position)}, {"force", point(force)}, {"u_h_norm", norm}};
  }
  push.arrow["ended"] = push.arrow.value("ended", false) || end;
  while (static_cast<int>(pushes_.size()) > options_.max_history) pushes_.erase(pushes_.begin());
  if (!fresh && !end) return {};
  return {{{"type", "push"}, {"push", push.arrow}}};
}

ViewState::Frames ViewState::onBeta(const BetaReport& report) {
  json features = json::array();
  for (const FeatureEstimate& f : report.estimate.features) {
    features.push_back({{"name", f.name},
                        {"beta", f.beta},
                        {"p_relevant", f.p_relevant},
                        {"delta_phi", f.delta_phi},
                        {"status", toString(f.status())}});
  }
  json entry = {{"interaction_seq", report.interaction_seq},
                {"utime", report.utime},
                {"plan_id", report.plan_id},
                {"features", features}};
  keep(estimates_, entry);
  return {{{"type", "estimate"}, {"estimate", entry}}};
}

ViewState::Frames ViewState::onTheta(const ThetaState& theta) {
  if (theta.seq == theta_seq_) return {};
  theta_seq_ = theta.seq;
  // NaN (no push yet, or u* did not converge) goes out as JSON null.
  json entry = {{"utime", theta.utime},
                {"seq", theta.seq},
                {"interaction_seq", theta.interaction_seq},
                {"features", theta.features},
                {"theta", vec(theta.theta)},
                {"p_relevant", vec(theta.p_relevant)},
                {"p_sequential", vec(theta.p_sequential)},
                {"method", toString(theta.method)},
                {"relevance_mode", toString(theta.relevance_mode)}};
  keep(thetas_, entry);
  return {{{"type", "theta"}, {"theta", entry}}};
}

ViewState::Frames ViewState::onHeartbeat(const ServiceHeartbeat& h) {
  json entry = {{"name", h.name},   {"host", h.host},     {"pid", h.pid},
                {"state", toString(h.state)}, {"detail", h.detail}, {"utime", h.utime}};
  health_[h.name] = entry;
  return {{{"type", "health"}, {"health", entry}}};
}

ViewState::Frames ViewState::onMisspecification(const MisspecificationReport& report) {
  const MisspecificationVerdict& v = report.verdict;
  misspecification_ = {{"utime", report.utime},
                       {"interaction_seq", report.interaction_seq},
                       {"alarm", v.alarm},
                       {"suggestion", v.suggestion},
                       {"pushes", v.pushes},
                       {"pushes_below", v.pushes_below},
                       {"evidence_pushes", v.evidence_pushes},
                       {"candidates", v.candidate_evidence},
                       {"known", v.known_evidence},
                       {"chance", v.chance}};
  return {{{"type", "misspecification"}, {"misspecification", misspecification_}}};
}

json ViewState::snapshot() const {
  json pushes = json::array(), health = json::array();
  for (const auto& [seq, push] : pushes_) pushes.push_back(push.arrow);
  for (const auto& [name, entry] : health_) health.push_back(entry);
  json executed = json::array();
  // Only what arm frames have carried: the next one brings the rest.
  for (size_t i = 0; i < executed_sent_; ++i) executed.push_back(executed_[i]);
  return {{"type", "snapshot"},
          {"scene", sceneJson(task_, urdf_url_)},
          {"arm", armJson()},
          {"executed", executed},
          {"plan", plan_},
          {"pushes", pushes},
          {"estimates", estimates_},
          {"thetas", thetas_},
          {"misspecification", misspecification_},
          {"health", health}};
}

}  // namespace phri::viz
