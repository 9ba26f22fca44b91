#include <phri/bus/lcm_arm.hpp>

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri::lcmio {
namespace {

std::vector<double> toStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// A per-joint array of an incoming message: the declared size, the actual size, all finite.
Eigen::VectorXd joints(const std::vector<double>& values, int dof, const std::string& channel, const char* field) {
  if (static_cast<int>(values.size()) != dof) {
    throw InputError(channel, fmt::format("{} has {} values, expected {}", field, values.size(), dof));
  }
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(values.data(), dof);
  if (!v.allFinite()) throw InputError(channel, fmt::format("{} is not finite", field));
  return v;
}

Eigen::Vector3d vec3(const double (&values)[3], const std::string& channel, const char* field) {
  const Eigen::Vector3d v(values[0], values[1], values[2]);
  if (!v.allFinite()) throw InputError(channel, fmt::format("{} is not finite", field));
  return v;
}

}  // namespace

phri::arm_status_t toLcm(const ArmStatus& s, const std::vector<std::string>& joint_names) {
  phri::arm_status_t msg;
  msg.utime = s.utime;
  msg.seq = s.seq;
  msg.num_joints = static_cast<int32_t>(s.q.size());
  msg.joint_names = joint_names;
  msg.joint_names.resize(s.q.size());
  msg.q = toStd(s.q);
  msg.dq = toStd(s.dq);
  msg.tau_measured = toStd(s.tau_measured);
  msg.tau_external = toStd(s.tau_external);
  msg.plan_id = s.plan_id;
  msg.trajectory_time = s.trajectory_time;
  msg.mode = static_cast<int8_t>(s.mode);
  msg.limited = s.limited;
  msg.refused_plan_id = s.refused_plan_id;
  msg.reason = s.reason;
  return msg;
}

ArmStatus fromLcm(const phri::arm_status_t& msg, int dof, const std::string& channel) {
  if (msg.num_joints != dof) throw InputError(channel, fmt::format("num_joints {} is not the arm's {}", msg.num_joints, dof));
  ArmStatus s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  s.q = joints(msg.q, dof, channel, "q");
  s.dq = joints(msg.dq, dof, channel, "dq");
  s.tau_measured = joints(msg.tau_measured, dof, channel, "tau_measured");
  s.tau_external = joints(msg.tau_external, dof, channel, "tau_external");
  if (msg.mode < 0 || msg.mode > 3) throw InputError(channel, fmt::format("unknown mode {}", msg.mode));
  s.mode = static_cast<ArmMode>(msg.mode);
  s.plan_id = msg.plan_id;
  s.trajectory_time = msg.trajectory_time;
  if ((msg.limited & ~kLimitedAll) != 0) throw InputError(channel, fmt::format("unknown limited bits {:#x}", msg.limited));
  s.limited = msg.limited;
  s.refused_plan_id = msg.refused_plan_id;
  s.reason = msg.reason;
  if (s.mode == ArmMode::kTracking && !std::isfinite(s.trajectory_time)) {
    throw InputError(channel, "trajectory_time is not finite");
  }
  return s;
}

phri::trajectory_t toLcm(const TimedPlan& plan, int64_t utime) {
  const Trajectory& t = plan.trajectory;
  phri::trajectory_t msg;
  msg.utime = utime;
  msg.plan_id = plan.plan_id;
  msg.start_utime = plan.start_utime;
  msg.theta_seq = -1;
  msg.num_joints = t.dof();
  msg.num_waypoints = t.numWaypoints();
  msg.num_features = 0;
  msg.joint_names = t.joint_names;
  msg.joint_names.resize(t.dof());
  msg.times = toStd(t.times);
  msg.waypoints.assign(t.numWaypoints(), std::vector<double>(t.dof()));
  for (int w = 0; w < t.numWaypoints(); ++w) {
    for (int j = 0; j < t.dof(); ++j) msg.waypoints[w][j] = t.waypoints(w, j);
  }
  return msg;
}

TimedPlan fromLcm(const phri::trajectory_t& msg, int dof, const std::string& channel) {
  const std::string where = fmt::format("{} plan {}", channel, msg.plan_id);
  if (msg.num_joints != dof) throw InputError(where, fmt::format("num_joints {} is not the arm's {}", msg.num_joints, dof));
  if (msg.num_waypoints < 2) throw InputError(where, fmt::format("{} waypoints, need at least 2", msg.num_waypoints));
  if (static_cast<int>(msg.times.size()) != msg.num_waypoints || static_cast<int>(msg.waypoints.size()) != msg.num_waypoints ||
      static_cast<int>(msg.joint_names.size()) != dof) {
    throw InputError(where, "array sizes disagree with num_waypoints/num_joints");
  }
  TimedPlan plan;
  plan.plan_id = msg.plan_id;
  plan.start_utime = msg.start_utime;
  Trajectory& t = plan.trajectory;
  t.times = Eigen::Map<const Eigen::VectorXd>(msg.times.data(), msg.num_waypoints);
  t.waypoints.resize(msg.num_waypoints, dof);
  for (int w = 0; w < msg.num_waypoints; ++w) {
    if (static_cast<int>(msg.waypoints[w].size()) != dof) throw InputError(where, fmt::format("waypoint {} has {} values", w, msg.waypoints[w].size()));
    for (int j = 0; j < dof; ++j) t.waypoints(w, j) = msg.waypoints[w][j];
  }
  // Empty names are allowed (an anonymous plan); given names must all be given.
  bool any_name = false;
  for (const auto& n : msg.joint_names) any_name = any_name || !n.empty();
  if (any_name) t.joint_names = msg.joint_names;
  t.validate(where);  // increasing times, finite values
  return plan;
}

phri::human_wrench_t toLcm(const TimedWrench& w) {
  phri::human_wrench_t msg;
  msg.utime = w.utime;
  msg.seq = w.seq;
  msg.link = w.link;
  for (int k = 0; k < 3; ++k) {
    msg.point[k] = w.point[k];
    msg.force[k] = w.force[k];
    msg.torque[k] = w.torque[k];
  }
  msg.duration = w.duration;
  return msg;
}

TimedWrench fromLcm(const phri::human_wrench_t& msg, const std::string& channel) {
  TimedWrench w;
  w.utime = msg.utime;
  w.seq = msg.seq;
  w.link = msg.link;
  if (w.link.empty()) throw InputError(channel, "link is empty");
  w.point = vec3(msg.point, channel, "point");
  w.force = vec3(msg.force, channel, "force");
  w.torque = vec3(msg.torque, channel, "torque");
  if (!std::isfinite(msg.duration) || msg.duration < 0.0 || msg.duration > 10.0) {
    throw InputError(channel, fmt::format("duration {} is not in [0, 10] s", msg.duration));
  }
  w.duration = msg.duration;
  return w;
}

phri::interaction_t toLcm(const InteractionEvent& e) {
  phri::interaction_t msg;
  msg.utime = e.utime;
  msg.seq = e.seq;
  msg.plan_id = e.plan_id;
  msg.trajectory_time = e.trajectory_time;
  msg.num_joints = static_cast<int32_t>(e.u_h.size());
  msg.u_h = toStd(e.u_h);
  msg.q = toStd(e.q);
  msg.phase = static_cast<int8_t>(e.phase);
  return msg;
}

InteractionEvent fromLcm(const phri::interaction_t& msg, int dof, const std::string& channel) {
  if (msg.num_joints != dof) throw InputError(channel, fmt::format("num_joints is {}, expected {}", msg.num_joints, dof));
  if (msg.phase < 0 || msg.phase > 2) throw InputError(channel, fmt::format("unknown phase {}", msg.phase));
  if (!std::isfinite(msg.trajectory_time)) throw InputError(channel, "trajectory_time is not finite");
  InteractionEvent e;
  e.utime = msg.utime;
  e.seq = msg.seq;
  e.plan_id = msg.plan_id;
  e.trajectory_time = msg.trajectory_time;
  e.u_h = joints(msg.u_h, dof, channel, "u_h");
  e.q = joints(msg.q, dof, channel, "q");
  e.phase = static_cast<InteractionEvent::Phase>(msg.phase);
  return e;
}

EstopRequest fromLcm(const phri::estop_t& msg, const std::string& channel) {
  (void)channel;  // every field of an estop is usable; an ESTOP is never refused
  return EstopRequest{msg.utime, msg.engage != 0, msg.source, msg.reason};
}

ServiceHeartbeat fromLcm(const phri::heartbeat_t& msg, const std::string& channel) {
  if (msg.name.empty() || msg.name.size() > 128) throw InputError(channel, fmt::format("name has {} characters, expected 1 to 128", msg.name.size()));
  if (msg.state < 0 || msg.state > 3) throw InputError(channel, fmt::format("unknown state {}", msg.state));
  if (msg.utime < 0) throw InputError(channel, fmt::format("utime {} is negative", msg.utime));
  if (msg.host.size() > 256 || msg.detail.size() > 1024) throw InputError(channel, "host or detail longer than 256 / 1024 characters");
  ServiceHeartbeat h;
  h.utime = msg.utime;
  h.name = msg.name;
  h.host = msg.host;
  h.pid = msg.pid;
  h.state = static_cast<ServiceHeartbeat::State>(msg.state);
  h.last_seq_handled = msg.last_seq_handled;
  h.detail = msg.detail;
  return h;
}

phri::heartbeat_t makeHeartbeat(int64_t utime, const std::string& name, int8_t state, int64_t last_seq,
                                const std::string& detail) {
  phri::heartbeat_t msg;
  msg.utime = utime;
  msg.name = name;
  char host[256] = {0};
  ::gethostname(host, sizeof(host) - 1);
  msg.host = host;
  msg.pid = static_cast<int32_t>(::getpid());
  msg.state = state;
  msg.last_seq_handled = last_seq;
  msg.detail = detail;
  return msg;
}

}  // namespace phri::lcmio
