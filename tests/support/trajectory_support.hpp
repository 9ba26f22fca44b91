#pragma once
// Helpers shared by the tests of common/trajectory: a 7-joint straight line.
#include <Eigen/Core>

#include <phri/trajectory/trajectory.hpp>

namespace phri::test {

inline Trajectory line7() {
  Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(7, 1.0, 2.0);
  Eigen::VectorXd goal = Eigen::VectorXd::LinSpaced(7, 2.0, 4.0);
  return Trajectory::straightLine(start, goal, 20.0, 0.5);
}

}  // namespace phri::test
