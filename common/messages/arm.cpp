#include <phri/messages/arm.hpp>

namespace phri {

const char* toString(ArmMode mode) {
  switch (mode) {
    case ArmMode::kIdle: return "idle";
    case ArmMode::kTracking: return "tracking";
    case ArmMode::kHolding: return "holding";
    case ArmMode::kEstop: return "estop";
  }
  return "unknown";
}

}  // namespace phri
