#include <phri/util/utime_gate.hpp>

namespace phri {

std::optional<std::string> UtimeGate::admit(int64_t utime) {
  jumped_ = false;
  if (!last_ || (utime > *last_ && utime - *last_ <= max_jump_)) {
    last_ = utime;
    candidate_.reset();
    candidate_count_ = 0;
    return std::nullopt;
  }
  const bool continues = candidate_ && utime > *candidate_ && utime - *candidate_ <= max_jump_;
  candidate_count_ = continues ? candidate_count_ + 1 : 1;
  candidate_ = utime;
  if (candidate_count_ >= confirm_) {
    last_ = utime;
    candidate_.reset();
    candidate_count_ = 0;
    jumped_ = true;
    return std::nullopt;
  }
  if (utime <= *last_) return "utime " + std::to_string(utime) + " is not after the last one (" + std::to_string(*last_) + ")";
  return "utime " + std::to_string(utime) + " is " + std::to_string((utime - *last_) / 1000) +
         " ms after the last one (" + std::to_string(*last_) + "): a jump, followed only once confirmed";
}

}  // namespace phri
