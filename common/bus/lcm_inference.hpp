#pragma once
/// @file
/// Conversions between the inference-side LCM messages (BETA_ESTIMATE, THETA, MISSPECIFICATION)
/// and phri's plain values, validating every incoming message: a bad one throws
/// InputError("<channel>", "<problem>").

#include <phri/beta_estimate_t.hpp>
#include <phri/misspecification_t.hpp>
#include <phri/theta_t.hpp>

#include <string>

#include <phri/messages/beta_estimate.hpp>
#include <phri/messages/misspecification.hpp>
#include <phri/messages/theta.hpp>

namespace phri::lcmio {

phri::beta_estimate_t toLcm(const BetaReport& report);
BetaReport fromLcm(const phri::beta_estimate_t& msg, const std::string& channel);

/// The monitor's verdict after the push of `utime` / `interaction_seq`.
phri::misspecification_t toLcm(const MisspecificationVerdict& verdict, int64_t utime, int64_t interaction_seq);
/// Throws InputError naming `channel` for sizes that disagree, an unnamed or repeated feature,
/// evidence outside [0, 1] (or NaN), negative counts, or an empty suggestion.
MisspecificationReport fromLcm(const phri::misspecification_t& msg, const std::string& channel);

phri::theta_t toLcm(const ThetaState& state);
ThetaState fromLcm(const phri::theta_t& msg, const std::string& channel);

}  // namespace phri::lcmio
