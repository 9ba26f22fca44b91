// The URDF loader (common/robot/robot_model.hpp): any text, as a robot description. A model it
// accepts must also survive what every user of it does first: forward kinematics at q = 0.
#include <phri/robot/forward_kinematics.hpp>
#include <phri/robot/robot_model.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  phri::fuzz::expectOnlyInputError([&] {
    const phri::RobotModel model = phri::RobotModel::fromUrdfString(xml, "fuzzed.urdf");
    phri::ForwardKinematics kinematics(model);
    kinematics.update(Eigen::VectorXd::Zero(model.dof()));
    for (int link = 0; link < model.numLinks(); ++link) {
      if (!kinematics.linkPose(link).matrix().allFinite()) throw phri::InputError("fuzzed.urdf", "a non-finite pose");
    }
  });
  return 0;
}
