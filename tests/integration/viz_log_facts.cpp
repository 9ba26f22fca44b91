// Test helper for tests/integration/viz_page.sh: what phri-viz's page must show after a log
// has been played, read from the log with phri's own reader. Prints JSON: the last ARM_STATUS
// (utime, q), the number of pushes (distinct INTERACTION seqs), the last THETA, the number
// of θ̂ changes (THETAs with a new seq) and the last MISSPECIFICATION verdict (null if none).
//   viz_log_facts LOG DOF
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include <phri/bus/run_log_reader.hpp>
#include <phri/util/error.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s LOG DOF\n", argv[0]);
    return 2;
  }
  try {
    const phri::RunLog log = phri::readRunLog(argv[1], std::atoi(argv[2]));
    if (log.arm.empty() || log.thetas.empty()) throw phri::InputError(argv[1], "no ARM_STATUS or no THETA");
    std::set<int64_t> pushes;
    for (const auto& e : log.interactions) pushes.insert(e.seq);
    int64_t theta_changes = 0, last_seq = -1;  // what a page keeps: a THETA whose seq is new
    for (const auto& t : log.thetas) {
      if (t.seq != last_seq) ++theta_changes;
      last_seq = t.seq;
    }
    const phri::ArmStatus& arm = log.arm.back();
    const phri::ThetaState& theta = log.thetas.back();
    const nlohmann::json out = {
        {"last_arm", {{"utime", arm.utime}, {"q", std::vector<double>(arm.q.data(), arm.q.data() + arm.q.size())}}},
        {"pushes", pushes.size()},
        {"theta_changes", theta_changes},
        {"last_theta",
         {{"seq", theta.seq},
          {"features", theta.features},
          {"theta", std::vector<double>(theta.theta.data(), theta.theta.data() + theta.theta.size())}}},
        {"last_verdict", nullptr},
        {"undecodable", log.undecodable}};
    nlohmann::json facts = out;
    if (!log.verdicts.empty()) {
      const phri::MisspecificationVerdict& v = log.verdicts.back().verdict;
      facts["last_verdict"] = {{"alarm", v.alarm}, {"suggestion", v.suggestion}, {"candidates", v.candidate_evidence},
                               {"known", v.known_evidence}, {"chance", v.chance}};
    }
    std::cout << facts.dump() << "\n";
  } catch (const phri::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
