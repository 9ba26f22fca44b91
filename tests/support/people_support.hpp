#pragma once
// Helpers shared by the tests of the calibrated simulated people (the calibration, the people
// file, the simulated person): a population with known parameters, temporary file names.
#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <phri/sim/person_model.hpp>

namespace phri::test {

inline std::string temporaryPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("phri_people_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A population with round, known numbers (7 joints, residual along joints 1 and 4).
inline PersonPopulation knownPopulation() {
  PersonPopulation p;
  p.efficiency.mean = {{"table", 0.8}, {"cup", -0.2}, {"default", 0.3}};
  p.efficiency.between_person_sd = 0.4;
  p.efficiency.within_person_sd = 0.7;
  p.magnitude.mean = {{"table", 2.0}, {"cup", 1.6}, {"default", 1.8}};
  p.magnitude.between_person_sd = 0.15;
  p.magnitude.within_person_sd = 0.4;
  p.detection_thresholds = (Eigen::VectorXd(7) << 4.0, 5.0, 3.0, 4.0, 1.5, 1.5, 1.5).finished();
  ResidualDirection r;
  r.mean = Eigen::VectorXd::Zero(7);
  r.mean[0] = 0.6;
  r.mean[3] = -0.3;
  r.covariance = 0.04 * Eigen::MatrixXd::Identity(7, 7);
  r.samples = 100;
  p.residual["default"] = r;
  p.accident = r;
  p.first_push = {std::log(3.0), 0.3, 0.0};
  p.gap = {std::log(0.3), 0.4, 0.5};
  p.stop_probability = 0.35;
  return p;
}

}  // namespace phri::test
