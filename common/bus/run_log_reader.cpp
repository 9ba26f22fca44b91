#include <phri/bus/run_log_reader.hpp>

#include <set>

#include <lcm/lcm-cpp.hpp>

#include <phri/arm_status_t.hpp>
#include <phri/beta_estimate_t.hpp>
#include <phri/interaction_t.hpp>
#include <phri/misspecification_t.hpp>
#include <phri/theta_t.hpp>
#include <phri/trajectory_t.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

/// Decodes one event as `Message` and converts it; false when either step rejects it.
template <typename Message, typename Convert>
bool decodeInto(const lcm::LogEvent& event, Convert&& convert) {
  Message msg;
  if (msg.decode(event.data, 0, static_cast<int>(event.datalen)) < 0) return false;
  try {
    convert(msg);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

RunLog readRunLog(const std::string& path, int dof, const Channels& channels) {
  lcm::LogFile file(path, "r");
  if (!file.good()) throw InputError(path, "cannot be read as an LCM log");
  RunLog run;
  std::set<int64_t> plan_ids;
  const std::string arm = channels("ARM_STATUS"), plan = channels("TRAJECTORY"), beta = channels("BETA_ESTIMATE"),
                    theta = channels("THETA"), interaction = channels("INTERACTION"),
                    misspecification = channels("MISSPECIFICATION");
  while (const lcm::LogEvent* event = file.readNextEvent()) {
    const std::string& channel = event->channel;
    bool ok = true;
    if (channel == arm) {
      ok = decodeInto<arm_status_t>(*event, [&](const arm_status_t& m) { run.arm.push_back(lcmio::fromLcm(m, dof, channel)); });
    } else if (channel == plan) {
      ok = decodeInto<trajectory_t>(*event, [&](const trajectory_t& m) {
        // The planner sends its current plan again every second: one entry per plan.
        if (plan_ids.insert(m.plan_id).second) run.plans.push_back(lcmio::fromLcm(m, dof, channel));
      });
    } else if (channel == beta) {
      ok = decodeInto<beta_estimate_t>(*event, [&](const beta_estimate_t& m) { run.estimates.push_back(lcmio::fromLcm(m, channel)); });
    } else if (channel == theta) {
      ok = decodeInto<theta_t>(*event, [&](const theta_t& m) { run.thetas.push_back(lcmio::fromLcm(m, channel)); });
    } else if (channel == interaction) {
      ok = decodeInto<interaction_t>(*event, [&](const interaction_t& m) {
        run.interactions.push_back(lcmio::fromLcm(m, dof, channel));
      });
    } else if (channel == misspecification) {
      ok = decodeInto<misspecification_t>(*event, [&](const misspecification_t& m) { run.verdicts.push_back(lcmio::fromLcm(m, channel)); });
    }
    if (!ok) ++run.undecodable;
  }
  return run;
}

}  // namespace phri
