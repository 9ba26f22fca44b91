// phri driver-check: the arm-driver contract (docs/driver-contract.md) checked from outside,
// against whatever driver answers on the bus. It stands in for the planner (plans, commander
// HEARTBEAT), so nothing else may command the arm while it runs; docs/hardware.md says how to
// run it against a real arm (safe pose first, hand on the e-stop).
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include <phri/arm_status_t.hpp>
#include <phri/estop_t.hpp>
#include <phri/heartbeat_t.hpp>
#include <phri/human_wrench_t.hpp>
#include <phri/trajectory_t.hpp>

#include <phri/bus/command_publish.hpp>
#include <phri/bus/lcm_arm.hpp>
#include <phri/driver/conformance.hpp>
#include <phri/messages/channels.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "bus_support.hpp"
#include "commands.hpp"

namespace phri::cli {
namespace {

using conformance::ClauseResult;
using Verdict = ClauseResult::Verdict;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string url, prefix, task, report, commander = "phri-planner", auth_key;
  double status_rate = 100.0, max_watchdog = 5.0, max_tracking_error = 0.05, timeout = 10.0;
  int joint = 7;
  bool wrench = false;
};

/// The check's side of the bus: the driver's statuses as they arrive, and the commands it sends.
class DriverProbe {
 public:
  DriverProbe(lcm::LCM& lcm, const Options& options, const RobotModel& model)
      : lcm_(lcm), options_(options), model_(model), channels_{options.prefix},
        signer_(signerFromKeyFile(options.auth_key, "phri driver-check")) {
    lcm.subscribe(channels_("ARM_STATUS"), &DriverProbe::onStatus, this)->setQueueCapacity(1000);
  }

  /// Handles messages for `seconds`, sending the commander's HEARTBEAT every 0.2 s while alive.
  void spin(double seconds) { waitUntil([] { return false; }, seconds); }
  /// Handles messages until `done` or `seconds` pass; whether `done` came.
  bool waitUntil(const std::function<bool()>& done, double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
      if (Clock::now() >= deadline) return false;
      if (heartbeats && Clock::now() - last_heartbeat_ > std::chrono::milliseconds(200)) heartbeat();
      lcm_.handleTimeout(5);
    }
    return true;
  }
  void heartbeat() {
    const phri::heartbeat_t msg = lcmio::makeHeartbeat(last().utime, options_.commander, phri::heartbeat_t::STATE_RUNNING, -1, "driver-check");
    lcm_.publish(channels_("HEARTBEAT"), &msg);
    last_heartbeat_ = Clock::now();
  }

  int64_t nextPlanId() { return next_id_ = std::max(next_id_ + 1, last().utime); }
  void send(const TimedPlan& plan) { sendRaw(lcmio::toLcm(plan, last().utime)); }
  void sendRaw(const phri::trajectory_t& msg) {
    sent_ = Clock::now();
    publishCommand(lcm_, signer_.get(), channels_("TRAJECTORY"), msg);
  }
  void estop(bool engage) {
    phri::estop_t msg;
    msg.utime = last().utime;
    msg.source = "phri driver-check";
    msg.engage = engage;
    msg.reason = engage ? "checking the latch" : "checking the release";
    sent_ = Clock::now();
    publishCommand(lcm_, signer_.get(), channels_("ESTOP"), msg);
  }
  void wrench(const TimedWrench& wrench) {
    const phri::human_wrench_t msg = lcmio::toLcm(wrench);
    lcm_.publish(channels_("HUMAN_WRENCH"), &msg);
  }

  const ArmStatus& last() const { return statuses_.back(); }
  bool any() const { return !statuses_.empty(); }
  size_t mark() const { return statuses_.size(); }
  std::vector<ArmStatus> since(size_t mark) const { return {statuses_.begin() + static_cast<long>(mark), statuses_.end()}; }
  /// s from the last command sent to the arrival of status `index`.
  double sinceSent(size_t index) const { return std::chrono::duration<double>(arrivals_[index] - sent_).count(); }
  size_t firstSince(size_t mark, const std::function<bool(const ArmStatus&)>& match) const {
    for (size_t i = mark; i < statuses_.size(); ++i) {
      if (match(statuses_[i])) return i;
    }
    return statuses_.size();
  }
  const ArmStatus& at(size_t index) const { return statuses_[index]; }
  bool tracks(int64_t id) const { return any() && last().mode == ArmMode::kTracking && last().plan_id == id; }
  int bad_statuses = 0;
  std::string bad_status_reason;
  bool heartbeats = true;

 private:
  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
    try {
      statuses_.push_back(lcmio::fromLcm(*msg, model_.dof(), channel));
      arrivals_.push_back(Clock::now());
    } catch (const InputError& e) {
      ++bad_statuses;
      bad_status_reason = e.what();
    }
  }

  lcm::LCM& lcm_;
  const Options& options_;
  const RobotModel& model_;
  Channels channels_;
  std::unique_ptr<CommandSigner> signer_;
  std::vector<ArmStatus> statuses_;
  std::vector<Clock::time_point> arrivals_;
  Clock::time_point last_heartbeat_{}, sent_{};
  int64_t next_id_ = 0;
};

ClauseResult result(std::string clause, bool pass, std::string measured, std::string expected) {
  return {std::move(clause), pass ? Verdict::kPass : Verdict::kFail, std::move(measured), std::move(expected)};
}

/// Offers `plan`, which the driver must refuse, and says whether it did (refused_plan_id)
/// without tracking it; a driver that tracks it is at once given a plan that holds.
ClauseResult expectRefusal(DriverProbe& probe, const std::string& clause, const TimedPlan& plan) {
  probe.send(plan);
  const size_t mark = probe.mark();
  probe.waitUntil([&] { return probe.last().refused_plan_id == plan.plan_id || probe.tracks(plan.plan_id); }, 0.5);
  if (probe.tracks(plan.plan_id)) {
    probe.send(conformance::holdPlan(probe.nextPlanId(), probe.last().utime, probe.last().q, 5.0));
    probe.spin(0.2);
    return result(clause, false, fmt::format("plan {} accepted and tracked", plan.plan_id), "refused, never tracked");
  }
  const bool refused = probe.last().refused_plan_id == plan.plan_id;
  const std::string reason = probe.last().reason.empty() ? "no reason given" : "\"" + probe.last().reason + "\"";
  const double moved = conformance::maxDrift(probe.since(mark), probe.at(mark > 0 ? mark - 1 : 0).q);
  return result(clause, refused && !probe.last().reason.empty() && moved < 0.005,
                refused ? fmt::format("refused: {}; moved {:.4f} rad", reason, moved) : "no refusal within 0.5 s",
                "refused_plan_id and a reason on ARM_STATUS, arm still");
}

std::vector<ClauseResult> runChecks(DriverProbe& probe, const Options& options, const Task& task) {
  const RobotModel& model = *task.robot;
  std::vector<ClauseResult> out;
  const int joint = options.joint - 1;
  const double period = 1.0 / options.status_rate;

  // Start guard: only a driver heard from its first status can be checked.
  const bool fresh = probe.last().seq <= 5;
  if (fresh) {
    const TimedPlan early = conformance::holdPlan(probe.nextPlanId(), probe.last().utime, probe.last().q, 5.0);
    ClauseResult guard = expectRefusal(probe, "start guard", early);
    guard.expected = "a plan within the start guard of the first status is refused";
    out.push_back(guard);
  } else {
    out.push_back({"start guard", Verdict::kNotChecked, fmt::format("the driver was running (first status seen: seq {})", probe.last().seq),
                   "start driver-check before the driver to check it"});
  }
  probe.spin(1.5);  // past any start guard

  const size_t rate_mark = probe.mark();
  probe.spin(2.0);
  const conformance::RateFigures rate = conformance::statusRate(probe.since(rate_mark));
  out.push_back(result("status rate", std::abs(rate.rate - options.status_rate) <= 0.05 * options.status_rate &&
                                          rate.p99_jitter <= 0.2 * period,
                       fmt::format("{:.1f} Hz, p99 jitter {:.2f} ms over {} statuses ({} lost)", rate.rate, 1e3 * rate.p99_jitter,
                                   rate.samples, rate.seq_gaps),
                       fmt::format("{:g} Hz ± 5 %, p99 jitter ≤ {:.1f} ms", options.status_rate, 200.0 * period)));
  out.push_back(result("monotonic utime", rate.monotonic && probe.bad_statuses == 0,
                       rate.monotonic ? fmt::format("increasing; {} malformed statuses{}", probe.bad_statuses,
                                                    probe.bad_statuses ? " (" + probe.bad_status_reason + ")" : "")
                                      : "a utime at or before its predecessor's",
                       "every ARM_STATUS later than the one before, all well-formed"));

  // Plan acceptance and tracking: out and back on one joint at a fifth of its speed limit.
  {
    const TimedPlan plan = conformance::excursionPlan(model, probe.nextPlanId(), probe.last().utime, probe.last().q, joint, 0.1, 0.2);
    const size_t mark = probe.mark();
    probe.send(plan);
    const bool tracked = probe.waitUntil([&] { return probe.tracks(plan.plan_id); }, 0.5);
    const double latency = tracked ? probe.sinceSent(probe.mark() - 1) : 0.0;
    probe.waitUntil([&] { return probe.last().mode != ArmMode::kTracking; }, plan.trajectory.duration() + 2.0);
    const auto error = conformance::trackingError(probe.since(mark), plan);
    out.push_back(result("plan acceptance", tracked && latency <= 3 * period + 0.005 && probe.last().mode == ArmMode::kIdle,
                         tracked ? fmt::format("tracked {:.1f} ms after sending, then {}", 1e3 * latency, toString(probe.last().mode))
                                 : "not tracked within 0.5 s",
                         "a valid plan tracked within 3 status periods, idle at its end"));
    out.push_back(result("tracking", error && *error <= options.max_tracking_error,
                         error ? fmt::format("max |q − plan| {:.4f} rad", *error) : "never tracked",
                         fmt::format("≤ {:g} rad", options.max_tracking_error)));
  }

  // Plans the driver must refuse. Each holds the arm 2 s before it breaks the contract.
  const auto now = [&] { return probe.last().utime; };
  out.push_back(expectRefusal(probe, "refuses: too fast", conformance::tooFastPlan(model, probe.nextPlanId(), now(), probe.last().q, joint, 2.0)));
  if (auto beyond = conformance::beyondLimitPlan(model, probe.nextPlanId(), now(), probe.last().q, 2.0)) {
    out.push_back(expectRefusal(probe, "refuses: beyond a position limit", *beyond));
  } else {
    out.push_back({"refuses: beyond a position limit", Verdict::kNotChecked, "no joint has position limits", ""});
  }
  {
    Eigen::VectorXd away = probe.last().q;
    away[joint] += 0.2;
    out.push_back(expectRefusal(probe, "refuses: starts away from the arm", conformance::holdPlan(probe.nextPlanId(), now(), away, 5.0)));
  }
  out.push_back(expectRefusal(probe, "refuses: stale",
                              conformance::holdPlan(probe.nextPlanId(), now() - 10'000'000, probe.last().q, 30.0)));
  {
    // Malformed: not decodable as a plan for this arm. The driver cannot name its id for sure;
    // it must not track it and must say why it holds.
    for (const std::string what : {"six joints", "a NaN waypoint"}) {
      phri::trajectory_t msg = lcmio::toLcm(conformance::holdPlan(probe.nextPlanId(), now(), probe.last().q, 5.0), now());
      if (what == "six joints") {
        msg.num_joints -= 1;
        msg.joint_names.pop_back();
        for (auto& row : msg.waypoints) row.pop_back();
      } else {
        msg.waypoints[1][0] = std::nan("");
      }
      const size_t mark = probe.mark();
      const Eigen::VectorXd q = probe.last().q;
      probe.sendRaw(msg);
      probe.spin(0.3);
      const bool tracked = probe.firstSince(mark, [&](const ArmStatus& s) { return s.plan_id == msg.plan_id; }) < probe.mark();
      const double moved = conformance::maxDrift(probe.since(mark), q);
      out.push_back(result("refuses: malformed (" + what + ")", !tracked && moved < 0.005 && probe.last().mode != ArmMode::kTracking,
                           tracked ? "tracked" : fmt::format("not tracked, {}; moved {:.4f} rad", toString(probe.last().mode), moved),
                           "never tracked, the arm still"));
    }
  }

  // Command expiry: a long slow plan, then silence (no plan, no commander HEARTBEAT).
  {
    const double amplitude = 0.1;
    const double leg = options.max_watchdog + 2.0;
    const double speed_fraction = amplitude / (leg * model.movableJoint(joint).limits.velocity);
    const TimedPlan plan = conformance::excursionPlan(model, probe.nextPlanId(), now(), probe.last().q, joint, amplitude, speed_fraction);
    probe.send(plan);
    probe.heartbeats = false;
    const bool tracked = probe.waitUntil([&] { return probe.tracks(plan.plan_id); }, 0.5);
    const bool held = tracked && probe.waitUntil([&] { return probe.last().mode == ArmMode::kHolding; }, options.max_watchdog + 0.5);
    const double after = held ? probe.sinceSent(probe.mark() - 1) : 0.0;
    const Eigen::VectorXd q_hold = probe.last().q;
    const size_t mark = probe.mark();
    probe.spin(1.0);
    const double drift = conformance::maxDrift(probe.since(mark), q_hold);
    probe.heartbeats = true;
    out.push_back(result("watchdog", held && after <= options.max_watchdog && drift <= 0.01,
                         held ? fmt::format("held {:.2f} s after the last command, drifted {:.4f} rad in the next 1 s", after, drift)
                              : fmt::format("no hold within {:g} s of the last command ({})", options.max_watchdog + 0.5,
                                            toString(probe.last().mode)),
                         fmt::format("holds within {:g} s without commands, drift ≤ 0.01 rad", options.max_watchdog)));
    if (!held) probe.send(conformance::holdPlan(probe.nextPlanId(), now(), probe.last().q, 5.0));
    probe.spin(0.3);
  }

  // E-stop: latched within one status period of its arrival, plans refused while latched; the
  // release leaves the arm holding until a new plan.
  {
    const TimedPlan plan = conformance::excursionPlan(model, probe.nextPlanId(), now(), probe.last().q, joint, 0.1, 0.05);
    probe.send(plan);
    probe.spin(0.5);
    const size_t mark = probe.mark();
    probe.estop(true);
    const bool latched = probe.waitUntil([&] { return probe.last().mode == ArmMode::kEstop; }, 0.5);
    const size_t latch_index = probe.firstSince(mark, [](const ArmStatus& s) { return s.mode == ArmMode::kEstop; });
    const double latency = latched ? probe.sinceSent(latch_index) : 0.0;
    const size_t before_latch = latch_index - mark;  // statuses after the request still moving
    probe.spin(0.5);
    const Eigen::VectorXd q_latched = probe.last().q;
    const size_t settled = probe.mark();
    const TimedPlan during = conformance::holdPlan(probe.nextPlanId(), now(), probe.last().q, 5.0);
    probe.send(during);
    probe.spin(0.5);
    const double drift = conformance::maxDrift(probe.since(settled), q_latched);
    const bool refused = probe.last().refused_plan_id == during.plan_id && probe.last().mode == ArmMode::kEstop;
    out.push_back(result("e-stop latch", latched && before_latch <= 1 && refused && drift <= 0.01,
                         latched ? fmt::format("latched {:.1f} ms after sending ({} status(es) before), plan while latched {}, drift {:.4f} rad",
                                               1e3 * latency, before_latch, refused ? "refused" : "not refused", drift)
                                 : "no MODE_ESTOP within 0.5 s",
                         "MODE_ESTOP on the next status, plans refused, the arm still"));
    probe.estop(false);
    const bool released = probe.waitUntil([&] { return probe.last().mode != ArmMode::kEstop; }, 0.5);
    const ArmMode after = probe.last().mode;
    const Eigen::VectorXd q_released = probe.last().q;
    const size_t release_mark = probe.mark();
    probe.spin(1.0);
    const bool stayed = probe.firstSince(release_mark, [](const ArmStatus& s) { return s.mode == ArmMode::kTracking; }) == probe.mark();
    const double moved = conformance::maxDrift(probe.since(release_mark), q_released);
    const TimedPlan resume = conformance::excursionPlan(model, probe.nextPlanId(), now(), probe.last().q, joint, 0.05, 0.2);
    probe.send(resume);
    const bool resumed = probe.waitUntil([&] { return probe.tracks(resume.plan_id); }, 0.5);
    probe.waitUntil([&] { return probe.last().mode != ArmMode::kTracking; }, resume.trajectory.duration() + 2.0);
    out.push_back(result("e-stop release", released && after == ArmMode::kHolding && stayed && moved <= 0.005 && resumed,
                         released ? fmt::format("{} after the release, {} for 1 s (moved {:.4f} rad), a new plan {}", toString(after),
                                                stayed ? "still" : "tracking", moved, resumed ? "tracked" : "not tracked")
                                  : "still latched 0.5 s after the release",
                         "MODE_HOLDING, no motion until a new plan, which is tracked"));
  }

  // Torque sign: a known force at the feature frame's link (simulation: HUMAN_WRENCH).
  if (options.wrench) {
    const int link = task.frame.link;
    const std::string& link_name = model.links().at(static_cast<size_t>(link)).name;
    ForwardKinematics fk(model);
    fk.update(probe.last().q);
    Jacobian jacobian;
    fk.pointJacobian(link, Eigen::Vector3d::Zero(), jacobian);
    Eigen::Matrix<double, 6, 1> w;
    w << 0.0, 0.0, -20.0, 0.0, 0.0, 0.0;  // 20 N down
    const Eigen::VectorXd expected = jacobian.transpose() * w;
    const size_t quiet = probe.mark();
    probe.spin(0.5);
    const std::vector<ArmStatus> before = probe.since(quiet);
    TimedWrench push;
    push.utime = now();
    push.link = link_name;
    push.force = w.head<3>();
    push.duration = 0.6;
    probe.wrench(push);
    probe.spin(0.15);
    const size_t pushing = probe.mark();
    probe.spin(0.4);
    const auto mean = [](const std::vector<ArmStatus>& s) {
      Eigen::VectorXd m = Eigen::VectorXd::Zero(s.empty() ? 0 : s.front().tau_external.size());
      for (const ArmStatus& x : s) m += x.tau_external;
      return s.empty() ? m : Eigen::VectorXd(m / static_cast<double>(s.size()));
    };
    const Eigen::VectorXd measured = mean(probe.since(pushing)) - mean(before);
    const double c = conformance::cosine(measured, expected);
    out.push_back(result("torque sign", c >= 0.9,
                         fmt::format("cos(tau_external, Jᵀw) = {:+.3f} for 20 N down at {}{}", c, link_name,
                                     c <= -0.9 ? ": the opposite sign" : ""),
                         "tau_external = Jᵀw: + pushes toward +q (cos ≥ 0.9)"));
    probe.spin(0.5);
  } else {
    out.push_back({"torque sign", Verdict::kNotChecked, "no simulated wrench (--wrench)",
                   "on hardware: push the end effector down by hand and compare tau_external with docs/driver-contract.md"});
  }
  return out;
}

}  // namespace

void addDriverCheckCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("driver-check", "check an arm driver on the bus against the driver contract, clause by clause");
  auto o = std::make_shared<Options>();
  cmd->add_option("--lcm-url", o->url, "LCM URL (default: LCM's)");
  cmd->add_option("--channel-prefix", o->prefix, "prefix of the driver's channels");
  cmd->add_option("--task", o->task, "task file: the robot (URDF) and the feature frame's link")->required()->check(CLI::ExistingFile);
  cmd->add_option("--report", o->report, "also write the results to this JSON file");
  cmd->add_option("--joint", o->joint, "joint (1-based) the probe plans move, by at most 0.1 rad")->check(CLI::PositiveNumber);
  cmd->add_option("--status-rate", o->status_rate, "the driver's ARM_STATUS rate, Hz")->check(CLI::PositiveNumber);
  cmd->add_option("--max-watchdog", o->max_watchdog, "s within which the arm must hold without commands")->check(CLI::PositiveNumber);
  cmd->add_option("--max-tracking-error", o->max_tracking_error, "rad")->check(CLI::PositiveNumber);
  cmd->add_option("--commander", o->commander, "the name whose HEARTBEAT feeds the driver's watchdog");
  cmd->add_option("--auth-key", o->auth_key, "sign plans and e-stop releases (a driver with auth_key_file)");
  cmd->add_option("--timeout", o->timeout, "s to wait for the driver's first ARM_STATUS")->check(CLI::PositiveNumber);
  cmd->add_flag("--wrench", o->wrench, "check the torque sign with a simulated push (HUMAN_WRENCH; simulators only)");
  cmd->footer("Runs from outside against the driver on the bus, standing in for the planner: nothing else may command the "
              "arm meanwhile. Moves one joint by at most 0.1 rad, slowly; every plan the driver must refuse holds the arm "
              "for its first 2 s, so a driver that takes one is stopped before it moves. Prints one line per clause (PASS, "
              "FAIL, NOT CHECKED) with the measured figure. Exit 0 when no clause failed, 1 when one did (or no driver "
              "answered), 2 on bad input. Start it before the driver to check the start guard.");
  cmd->callback([o] {
    const Task task = loadTask(o->task);
    if (o->joint > task.robot->dof()) throw InputError("--joint", fmt::format("the arm has {} joints", task.robot->dof()));
    lcm::LCM lcm(o->url);
    exitUnlessOpen(lcm, o->url);
    DriverProbe probe(lcm, *o, *task.robot);
    probe.heartbeats = false;
    if (!probe.waitUntil([&] { return probe.any(); }, o->timeout)) {
      std::cerr << "phri: driver-check: no ARM_STATUS within " << o->timeout << " s\n";
      std::exit(1);
    }
    probe.heartbeats = true;
    const std::vector<ClauseResult> results = runChecks(probe, *o, task);
    bool failed = false;
    nlohmann::json report = nlohmann::json::array();
    for (const ClauseResult& r : results) {
      failed |= r.verdict == Verdict::kFail;
      std::cout << fmt::format("{:<11} {}: {} ({})", conformance::toString(r.verdict), r.clause, r.measured, r.expected) << "\n";
      report.push_back({{"clause", r.clause}, {"verdict", conformance::toString(r.verdict)}, {"measured", r.measured}, {"expected", r.expected}});
    }
    std::cout << (failed ? "driver-check: FAILED" : "driver-check: passed") << std::endl;
    if (!o->report.empty()) {
      std::ofstream file(o->report);
      file << nlohmann::json{{"passed", !failed}, {"clauses", report}}.dump(1) << "\n";
      if (!file) throw InputError(o->report, "cannot write the report");
    }
    if (failed) std::exit(1);
  });
}

}  // namespace phri::cli
