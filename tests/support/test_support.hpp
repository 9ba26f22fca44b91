#pragma once
// Helpers shared by phri's tests: paths to shipped files, a pendulum URDF, seeded random configurations,
// running the phri CLI, temporary files, expected one-line input errors.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <phri/robot/robot_model.hpp>
#include <phri/util/error.hpp>

namespace phri::test {

inline std::string sourcePath(const std::string& relative) { return std::string(PHRI_SOURCE_DIR) + "/" + relative; }
inline std::string jacoUrdf() { return sourcePath("deploy/robots/j2s7s300.urdf"); }
inline std::string planarUrdf() { return sourcePath("tests/fixtures/planar_arm.urdf"); }
inline std::string defaultTask() { return sourcePath("deploy/tasks/default.yaml"); }

// One revolute joint about y carrying a point-like mass m at distance L along the link's x axis.
inline const char* kPendulum = R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base"/>
  <link name="bob">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/><child link="bob"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/>
  </joint>
</robot>)";

/// Uniform configuration inside the joint limits (continuous joints in [0, 2π)).
inline Eigen::VectorXd randomConfiguration(const RobotModel& robot, std::mt19937& rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const JointLimits& limits = robot.movableJoint(i).limits;
    const double lo = limits.has_position_limits ? limits.lower : 0.0;
    const double hi = limits.has_position_limits ? limits.upper : 6.283185307179586;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// A fresh directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("phri-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name, const std::string& contents = "") const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << contents;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// A file's whole contents ("" when it cannot be read).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the phri CLI with `arguments` (already shell-quoted), capturing stdout and stderr.
inline CommandResult runCli(const std::string& arguments) {
  TempDir dir;
  const std::string out = dir.path("out"), err = dir.path("err");
  const std::string command = std::string(PHRI_CLI) + " " + arguments + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  result.out = slurp(out);
  result.err = slurp(err);
  return result;
}

/// A CLI run that failed on bad input: exit code 2, nothing on stdout, exactly one line on
/// stderr containing `fragment`.
inline void expectOneLineError(const CommandResult& result, const std::string& fragment) {
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
  ASSERT_FALSE(result.err.empty());
  EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << "not one line: " << result.err;
  EXPECT_NE(result.err.find(fragment), std::string::npos) << result.err;
}

// Expects `f` to throw an InputError whose one-line message names `input` and says `words`.
template <typename F>
void expectInputError(F&& f, const std::string& input, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no error for " << words;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(input), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

// What a loader reports for bad input (its InputError's message), or "" when it accepted it.
template <typename F>
std::string errorOf(F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace phri::test
