// Test helper for replay.sh: compares the BETA_ESTIMATE messages and the THETA changes of two
// LCM logs (a recorded run and its replay). Exit 0 when both have the same messages in the
// same order with values equal to 1e-9; prints what it compared.
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <phri/beta_estimate_t.hpp>
#include <phri/theta_t.hpp>

namespace {

struct Outputs {
  std::vector<phri::beta_estimate_t> estimates;
  std::map<int64_t, phri::theta_t> thetas;  // by seq: republishes of one θ̂ count once
};

bool read(const char* path, Outputs& out) {
  lcm::LogFile log(path, "r");
  if (!log.good()) return false;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel == "BETA_ESTIMATE") {
      phri::beta_estimate_t msg;
      if (msg.decode(event->data, 0, event->datalen) >= 0) out.estimates.push_back(msg);
    } else if (event->channel == "THETA") {
      phri::theta_t msg;
      if (msg.decode(event->data, 0, event->datalen) >= 0 && msg.seq > 0) out.thetas[msg.seq] = msg;
    }
  }
  return true;
}

bool near(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);  // "none" on both sides
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s RECORDED.log REPLAYED.log\n", argv[0]);
    return 2;
  }
  Outputs a, b;
  if (!read(argv[1], a) || !read(argv[2], b)) {
    std::fprintf(stderr, "log_compare: cannot read a log\n");
    return 2;
  }
  std::printf("recorded: %zu estimates, %zu θ̂ changes; replayed: %zu estimates, %zu θ̂ changes\n", a.estimates.size(),
              a.thetas.size(), b.estimates.size(), b.thetas.size());
  if (a.estimates.empty() || a.thetas.empty()) return 1;
  if (a.estimates.size() != b.estimates.size() || a.thetas.size() != b.thetas.size()) return 1;
  double worst = 0.0;
  for (size_t i = 0; i < a.estimates.size(); ++i) {
    const auto &x = a.estimates[i], &y = b.estimates[i];
    if (x.interaction_seq != y.interaction_seq || x.utime != y.utime || x.num_features != y.num_features) return 1;
    for (int f = 0; f < x.num_features; ++f) {
      const auto &p = x.features[f], &q = y.features[f];
      if (p.name != q.name || p.status != q.status) return 1;
      for (const auto& [u, v] : {std::pair{p.delta_phi, q.delta_phi}, {p.beta, q.beta}, {p.p_relevant, q.p_relevant},
                                 {p.u_star_norm2, q.u_star_norm2}, {p.log_likelihood_ratio, q.log_likelihood_ratio}}) {
        if (!near(u, v)) return 1;
        worst = std::max(worst, std::abs(u - v));
      }
    }
  }
  for (const auto& [seq, x] : a.thetas) {
    const auto it = b.thetas.find(seq);
    if (it == b.thetas.end() || it->second.theta.size() != x.theta.size() || it->second.interaction_seq != x.interaction_seq ||
        it->second.relevance_mode != x.relevance_mode) {
      return 1;
    }
    const auto& y = it->second;
    for (size_t i = 0; i < x.theta.size(); ++i) {
      // θ̂ and both relevance numbers of the push behind it (per push, sequential posterior)
      for (const auto& [u, v] : {std::pair{x.theta[i], y.theta[i]}, {x.p_relevant[i], y.p_relevant[i]},
                                 {x.p_sequential[i], y.p_sequential[i]}}) {
        if (!near(u, v)) return 1;
        if (!std::isnan(u)) worst = std::max(worst, std::abs(u - v));
      }
    }
  }
  std::printf("identical to %.3g\n", worst);
  return 0;
}
