#include <phri/bus/lcm_inference.hpp>

#include <fmt/format.h>

#include <cmath>
#include <map>

#include <phri/util/error.hpp>

namespace phri::lcmio {
namespace {

// CorrectionStatus ↔ feature_estimate_t::STATUS_* (same order by construction).
int8_t toLcmStatus(CorrectionStatus status) {
  switch (status) {
    case CorrectionStatus::kConverged: return phri::feature_estimate_t::STATUS_OK;
    case CorrectionStatus::kNoFeatureChange: return phri::feature_estimate_t::STATUS_NO_FEATURE_CHANGE;
    case CorrectionStatus::kNoPush: return phri::feature_estimate_t::STATUS_NO_PUSH;
    case CorrectionStatus::kNotConverged: return phri::feature_estimate_t::STATUS_NOT_CONVERGED;
    case CorrectionStatus::kUnreachable: return phri::feature_estimate_t::STATUS_UNREACHABLE;
  }
  return phri::feature_estimate_t::STATUS_NOT_CONVERGED;
}

CorrectionStatus fromLcmStatus(int8_t status, const std::string& channel) {
  switch (status) {
    case phri::feature_estimate_t::STATUS_OK: return CorrectionStatus::kConverged;
    case phri::feature_estimate_t::STATUS_NO_FEATURE_CHANGE: return CorrectionStatus::kNoFeatureChange;
    case phri::feature_estimate_t::STATUS_NO_PUSH: return CorrectionStatus::kNoPush;
    case phri::feature_estimate_t::STATUS_NOT_CONVERGED: return CorrectionStatus::kNotConverged;
    case phri::feature_estimate_t::STATUS_UNREACHABLE: return CorrectionStatus::kUnreachable;
  }
  throw InputError(channel, "unknown feature status " + std::to_string(status));
}

}  // namespace

namespace {

phri::feature_estimate_t toLcm(const FeatureEstimate& f) {
  phri::feature_estimate_t out;
  out.name = f.name;
  out.delta_phi = f.delta_phi;
  out.u_star_norm2 = f.u_star_norm2;
  out.beta = f.beta;
  out.p_relevant = f.p_relevant;
  out.log_likelihood_ratio = f.log_likelihood_ratio;
  out.status = toLcmStatus(f.status());
  return out;
}

FeatureEstimate fromLcm(const phri::feature_estimate_t& in, const std::string& channel) {
  if (in.name.empty()) throw InputError(channel, "a feature estimate has no name");
  if (!std::isfinite(in.delta_phi) || !std::isfinite(in.beta) || !std::isfinite(in.u_star_norm2) || in.beta < 0 ||
      in.u_star_norm2 < 0 || !std::isfinite(in.log_likelihood_ratio)) {
    throw InputError(channel, "feature '" + in.name + "' has a non-finite or negative value");
  }
  if (!(in.p_relevant >= 0.0 && in.p_relevant <= 1.0)) {
    throw InputError(channel, "feature '" + in.name + "' has p_relevant outside [0, 1]");
  }
  FeatureEstimate f;
  f.name = in.name;
  f.delta_phi = in.delta_phi;
  f.u_star_norm2 = in.u_star_norm2;
  f.beta = in.beta;
  f.p_relevant = in.p_relevant;
  f.log_likelihood_ratio = in.log_likelihood_ratio;
  f.correction.status = fromLcmStatus(in.status, channel);
  return f;
}

}  // namespace

phri::beta_estimate_t toLcm(const BetaReport& report) {
  phri::beta_estimate_t msg;
  msg.utime = report.utime;
  msg.interaction_seq = report.interaction_seq;
  msg.plan_id = report.plan_id;
  msg.u_h_norm2 = report.estimate.u_h_norm2;
  msg.num_features = static_cast<int32_t>(report.estimate.features.size());
  for (const FeatureEstimate& f : report.estimate.features) msg.features.push_back(toLcm(f));
  msg.num_candidates = static_cast<int32_t>(report.estimate.candidates.size());
  for (const FeatureEstimate& f : report.estimate.candidates) msg.candidates.push_back(toLcm(f));
  msg.num_joints = static_cast<int32_t>(report.estimate.goal.size());
  msg.goal.assign(report.estimate.goal.data(), report.estimate.goal.data() + report.estimate.goal.size());
  return msg;
}

BetaReport fromLcm(const phri::beta_estimate_t& msg, const std::string& channel) {
  if (msg.num_features < 0 || static_cast<size_t>(msg.num_features) != msg.features.size()) {
    throw InputError(channel, "num_features does not match the features sent");
  }
  if (msg.num_candidates < 0 || static_cast<size_t>(msg.num_candidates) != msg.candidates.size()) {
    throw InputError(channel, "num_candidates does not match the candidates sent");
  }
  if (!std::isfinite(msg.u_h_norm2) || msg.u_h_norm2 < 0) throw InputError(channel, "u_h_norm2 is not a non-negative number");
  BetaReport report;
  report.utime = msg.utime;
  report.interaction_seq = msg.interaction_seq;
  report.plan_id = msg.plan_id;
  report.estimate.u_h_norm2 = msg.u_h_norm2;
  for (const auto& in : msg.features) report.estimate.features.push_back(fromLcm(in, channel));
  for (const auto& in : msg.candidates) report.estimate.candidates.push_back(fromLcm(in, channel));
  if (msg.num_joints < 0 || static_cast<size_t>(msg.num_joints) != msg.goal.size()) {
    throw InputError(channel, "num_joints does not match the goal sent");
  }
  report.estimate.goal = Eigen::Map<const Eigen::VectorXd>(msg.goal.data(), static_cast<Eigen::Index>(msg.goal.size()));
  if (!report.estimate.goal.allFinite()) throw InputError(channel, "goal is not finite");
  return report;
}

phri::misspecification_t toLcm(const MisspecificationVerdict& verdict, int64_t utime, int64_t interaction_seq) {
  phri::misspecification_t msg;
  msg.utime = utime;
  msg.interaction_seq = interaction_seq;
  msg.alarm = verdict.alarm;
  msg.suggestion = verdict.suggestion;
  msg.pushes = verdict.pushes;
  msg.pushes_below = verdict.pushes_below;
  msg.evidence_pushes = verdict.evidence_pushes;
  const auto chance = [&](const std::string& name) {
    const auto it = verdict.chance.find(name);
    return it == verdict.chance.end() ? 1.0 : it->second;
  };
  for (const auto& [name, rho] : verdict.candidate_evidence) {
    msg.candidate_names.push_back(name);
    msg.candidate_evidence.push_back(rho);
    msg.candidate_chance.push_back(chance(name));
  }
  msg.num_candidates = static_cast<int32_t>(msg.candidate_names.size());
  for (const auto& [name, rho] : verdict.known_evidence) {
    msg.known_names.push_back(name);
    msg.known_evidence.push_back(rho);
    msg.known_chance.push_back(chance(name));
  }
  msg.num_known = static_cast<int32_t>(msg.known_names.size());
  return msg;
}

MisspecificationReport fromLcm(const phri::misspecification_t& msg, const std::string& channel) {
  const std::string where = channel + " after interaction " + std::to_string(msg.interaction_seq);
  MisspecificationReport report;
  MisspecificationVerdict& v = report.verdict;
  const auto evidence = [&](int32_t count, const std::vector<std::string>& names, const std::vector<double>& values,
                            const std::vector<double>& chances, const char* what) {
    if (count < 0 || names.size() != static_cast<size_t>(count) || values.size() != static_cast<size_t>(count) ||
        chances.size() != static_cast<size_t>(count)) {
      throw InputError(where, fmt::format("num_{} is {} for {} names, {} values and {} chances", what, count, names.size(),
                                          values.size(), chances.size()));
    }
    std::map<std::string, double> out;
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i].empty()) throw InputError(where, fmt::format("{} {} has no name", what, i));
      if (!(values[i] >= 0.0 && values[i] <= 1.0)) {
        throw InputError(where, fmt::format("evidence of '{}' is {}, not in [0, 1]", names[i], values[i]));
      }
      if (!(chances[i] > 0.0 && chances[i] <= 1.0)) {
        throw InputError(where, fmt::format("chance efficiency of '{}' is {}, not in (0, 1]", names[i], chances[i]));
      }
      if (!out.emplace(names[i], values[i]).second || !v.chance.emplace(names[i], chances[i]).second) {
        throw InputError(where, fmt::format("'{}' is named twice", names[i]));
      }
    }
    return out;
  };
  report.utime = msg.utime;
  report.interaction_seq = msg.interaction_seq;
  v.alarm = msg.alarm;
  if (msg.suggestion.empty()) throw InputError(where, "no suggestion (a candidate or \"unexplained\")");
  v.suggestion = msg.suggestion;
  if (msg.pushes < 0 || msg.pushes_below < 0 || msg.evidence_pushes < 0 || msg.pushes_below > msg.pushes ||
      msg.evidence_pushes > msg.pushes) {
    throw InputError(where, fmt::format("push counts {} / {} below / {} evidence are inconsistent", msg.pushes,
                                        msg.pushes_below, msg.evidence_pushes));
  }
  v.pushes = msg.pushes;
  v.pushes_below = msg.pushes_below;
  v.evidence_pushes = msg.evidence_pushes;
  v.candidate_evidence = evidence(msg.num_candidates, msg.candidate_names, msg.candidate_evidence, msg.candidate_chance, "candidates");
  v.known_evidence = evidence(msg.num_known, msg.known_names, msg.known_evidence, msg.known_chance, "known");
  return report;
}

phri::theta_t toLcm(const ThetaState& state) {
  phri::theta_t msg;
  msg.utime = state.utime;
  msg.seq = state.seq;
  msg.interaction_seq = state.interaction_seq;
  msg.num_features = static_cast<int32_t>(state.features.size());
  msg.feature_names = state.features;
  msg.theta.assign(state.theta.data(), state.theta.data() + state.theta.size());
  msg.method = toString(state.method);
  msg.relevance_mode = toString(state.relevance_mode);
  const auto n = static_cast<Eigen::Index>(state.features.size());
  const auto or_nan = [n](const Eigen::VectorXd& v) {
    return v.size() == n ? std::vector<double>(v.data(), v.data() + n) : std::vector<double>(static_cast<size_t>(n), std::nan(""));
  };
  msg.p_relevant = or_nan(state.p_relevant);
  msg.p_sequential = or_nan(state.p_sequential);
  return msg;
}

ThetaState fromLcm(const phri::theta_t& msg, const std::string& channel) {
  if (msg.num_features < 0 || static_cast<size_t>(msg.num_features) != msg.feature_names.size() ||
      msg.feature_names.size() != msg.theta.size() || msg.p_relevant.size() != msg.theta.size() ||
      msg.p_sequential.size() != msg.theta.size()) {
    throw InputError(channel, "num_features does not match the names, weights and relevance sent");
  }
  for (size_t i = 0; i < msg.theta.size(); ++i) {
    if (!std::isnan(msg.p_relevant[i]) && !(msg.p_relevant[i] >= 0.0 && msg.p_relevant[i] <= 1.0)) {
      throw InputError(channel, "p_relevant of '" + msg.feature_names[i] + "' is outside [0, 1]");
    }
    if (!std::isnan(msg.p_sequential[i]) && !(msg.p_sequential[i] > 0.0 && msg.p_sequential[i] < 1.0)) {
      throw InputError(channel, "p_sequential of '" + msg.feature_names[i] + "' is not strictly inside (0, 1)");
    }
  }
  ThetaState state;
  state.utime = msg.utime;
  state.seq = msg.seq;
  state.interaction_seq = msg.interaction_seq;
  state.features = msg.feature_names;
  state.theta = Eigen::Map<const Eigen::VectorXd>(msg.theta.data(), static_cast<Eigen::Index>(msg.theta.size()));
  if (!state.theta.allFinite()) throw InputError(channel, "θ̂ is not finite");
  state.method = parseLearningMethod(msg.method, channel + ": method");
  state.relevance_mode = parseRelevanceMode(msg.relevance_mode, channel + ": relevance_mode");
  state.p_relevant = Eigen::Map<const Eigen::VectorXd>(msg.p_relevant.data(), static_cast<Eigen::Index>(msg.p_relevant.size()));
  state.p_sequential = Eigen::Map<const Eigen::VectorXd>(msg.p_sequential.data(), static_cast<Eigen::Index>(msg.p_sequential.size()));
  return state;
}

}  // namespace phri::lcmio
