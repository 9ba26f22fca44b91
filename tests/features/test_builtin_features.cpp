// The built-in features: values and gradients against finite differences and by-hand sums.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include <phri/features/builtin_features.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

// A trajectory around the task's straight line, shaken so the end effector wanders into the
// human's and laptop's discs at some waypoints.
Eigen::MatrixXd shakenTrajectory(const Task& task, std::mt19937& rng, double amplitude) {
  Eigen::MatrixXd w = task.straightLine().waypoints;
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  for (int i = 1; i < w.rows(); ++i) {
    for (int j = 0; j < w.cols(); ++j) w(i, j) += noise(rng);
  }
  return w;
}

TEST(Features, EveryGradientMatchesFiniteDifferences) {
  const Task task = loadTask(test::defaultTask());
  FeatureSet features = task.featureSet();
  std::mt19937 rng(11);
  const double h = 1e-6;
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::MatrixXd w = shakenTrajectory(task, rng, 0.6);
    std::vector<Eigen::MatrixXd> gradients;
    features.evaluate(w, gradients);
    for (int f = 0; f < features.size(); ++f) {
      double worst = 0.0, scale = 1e-3;
      for (int i = 0; i < w.rows(); ++i) {
        for (int j = 0; j < w.cols(); ++j) {
          Eigen::MatrixXd wp = w, wm = w;
          wp(i, j) += h;
          wm(i, j) -= h;
          const double numeric = (features.evaluate(wp)[f] - features.evaluate(wm)[f]) / (2 * h);
          worst = std::max(worst, std::abs(numeric - gradients[f](i, j)));
          scale = std::max(scale, std::abs(numeric));
        }
      }
      EXPECT_LE(worst / scale, 1e-5) << features.feature(f).name() << " trial " << trial;
    }
  }
}

TEST(Features, GradientWithRespectToQOfEachConfigurationFeature) {
  const Task task = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  std::mt19937 rng(12);
  const double h = 1e-6;
  for (const auto& feature : task.features) {
    const auto* configuration = dynamic_cast<const ConfigurationFeature*>(feature.get());
    if (!configuration) continue;
    for (int trial = 0; trial < 30; ++trial) {
      // Near the human, so the proximity features are active.
      Eigen::VectorXd q = test::randomConfiguration(*task.robot, rng);
      Eigen::RowVectorXd analytic;
      const double value = configuration->value(kinematics.at(q, true), &analytic);
      ASSERT_TRUE(std::isfinite(value));
      for (int j = 0; j < q.size(); ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const double numeric = (configuration->value(kinematics.at(qp, false), nullptr) -
                                configuration->value(kinematics.at(qm, false), nullptr)) / (2 * h);
        EXPECT_NEAR(analytic[j], numeric, 1e-6) << feature->name() << " joint " << j;
      }
    }
  }
}

TEST(Features, TheUprightCupsGradientMatchesFiniteDifferencesAndPointsAsThePitchsDoes) {
  const Task task = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  const CupOrientationFeature pitch(1.5), upright(0.0, CupOrientationFeature::Form::kUpright);
  std::mt19937 rng(13);
  const double h = 1e-6;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*task.robot, rng);
    const FrameSample sample = kinematics.at(q, true);
    Eigen::RowVectorXd g_upright, g_pitch;
    const double value = upright.value(sample, &g_upright);
    const double p = pitch.value(sample, &g_pitch) - 1.5;
    EXPECT_NEAR(value, 1.0 + std::sin(p), 1e-12);
    // 1 + sin(pitch): the pitch's gradient scaled by cos(pitch) >= 0, the same direction.
    EXPECT_LE((g_upright - std::cos(p) * g_pitch).norm(), 1e-9 * std::max(1.0, g_pitch.norm()));
    for (int j = 0; j < q.size(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const double numeric = (upright.value(kinematics.at(qp, false), nullptr) - upright.value(kinematics.at(qm, false), nullptr)) / (2 * h);
      EXPECT_NEAR(g_upright[j], numeric, 1e-6) << "joint " << j;
    }
  }
}

// A correction that carries the cup past upright: from 0.02 rad short of it to 0.06 rad beyond.
// The pitch form reads the overshoot as a tilt of the same order as the correction; the
// upright form changes by second-order amounts only, and both have their minimum at upright.
TEST(Features, OnlyThePitchFormOfTheCupRisesToFirstOrderPastUpright) {
  const CupOrientationFeature pitch(1.5), upright(0.0, CupOrientationFeature::Form::kUpright);
  Eigen::Matrix3d at_upright;  // link x-axis up: R₂₀ = 1, pitch = −π/2
  at_upright.col(0) = Eigen::Vector3d::UnitZ();
  at_upright.col(1) = Eigen::Vector3d::UnitY();
  at_upright.col(2) = -Eigen::Vector3d::UnitX();
  auto tilted = [&](double angle) {
    FrameSample s;
    s.rotation = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix() * at_upright;
    return s;
  };
  const double before = -0.02, after = 0.06;
  const double pitch_change = pitch.value(tilted(after), nullptr) - pitch.value(tilted(before), nullptr);
  const double upright_change = upright.value(tilted(after), nullptr) - upright.value(tilted(before), nullptr);
  EXPECT_NEAR(pitch_change, std::abs(after) - std::abs(before), 1e-9);
  EXPECT_NEAR(upright_change, std::cos(before) - std::cos(after), 1e-12);
  EXPECT_LT(upright_change, 0.05 * pitch_change);
  for (const double angle : {-0.3, -0.01, 0.01, 0.3}) {
    EXPECT_GT(pitch.value(tilted(angle), nullptr), pitch.value(tilted(0.0), nullptr)) << angle;
    EXPECT_GT(upright.value(tilted(angle), nullptr), upright.value(tilted(0.0), nullptr)) << angle;
  }
  EXPECT_NEAR(upright.value(tilted(0.0), nullptr), 0.0, 1e-12);
}

TEST(Features, TableSumsLink7HeightOverWaypointsOneToLast) {
  const Task task = loadTask(test::defaultTask());
  FeatureSet features = task.featureSet();
  const Eigen::MatrixXd w = task.straightLine().waypoints;
  ASSERT_EQ(w.rows(), 41);
  ForwardKinematics fk(*task.robot);
  const int link7 = task.robot->linkIndex("j2s7s300_link_7");
  double expected = 0.0;
  for (int i = 1; i < 41; ++i) {
    fk.update(w.row(i).transpose());
    expected += fk.linkPose(link7).translation().z();
  }
  EXPECT_NEAR(features.evaluate(w)[features.find("table")], expected, 1e-12);
}

TEST(Features, ProximitySubsamplesFourTimesPerSegment) {
  const Task task = loadTask(test::defaultTask());
  const Eigen::MatrixXd w = task.straightLine().waypoints;
  ForwardKinematics fk(*task.robot);
  const int link7 = task.robot->linkIndex("j2s7s300_link_7");
  const Eigen::Vector2d human(0.0, -0.4);
  double expected = 0.0;
  for (int t = 0; t + 1 < w.rows(); ++t) {
    for (int k = 1; k <= 4; ++k) {
      fk.update((w.row(t) + k / 4.0 * (w.row(t + 1) - w.row(t))).transpose());
      expected += std::max(0.0, 0.7 - (fk.linkPose(link7).translation().head<2>() - human).norm());
    }
  }
  FeatureSet features = task.featureSet();
  const double value = features.evaluate(w)[features.find("human")];
  EXPECT_GT(value, 1.0);  // the default motion passes within 0.7 m of the person
  EXPECT_NEAR(value, expected, 1e-12);
}

TEST(Features, EfficiencyIsSquaredPathLength) {
  const Task task = loadTask(test::defaultTask());
  FeatureSet features = task.featureSet();
  const Trajectory line = task.straightLine();
  const double step2 = ((*task.goal_joints - task.start) / 40.0).squaredNorm();
  EXPECT_NEAR(features.evaluate(line.waypoints)[features.find("efficiency")], 40.0 * step2, 1e-12);
}

TEST(Features, SegmentEvaluationAddsUpToTheWhole) {
  const Task task = loadTask(test::defaultTask());
  FeatureSet features = task.featureSet();
  std::mt19937 rng(13);
  const Eigen::MatrixXd w = shakenTrajectory(task, rng, 0.3);
  const Eigen::VectorXd whole = features.evaluate(w);
  features.kinematics().reset(w, false);
  for (int f = 0; f < features.size(); ++f) {
    const double parts = features.feature(f).evaluateSegments(features.kinematics(), 0, 17, nullptr) +
                         features.feature(f).evaluateSegments(features.kinematics(), 17, 40, nullptr);
    EXPECT_NEAR(parts, whole[f], 1e-12) << features.feature(f).name();
  }
}

}  // namespace
}  // namespace phri
