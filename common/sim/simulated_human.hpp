#pragma once
/// @file
/// A simulated person with a hidden objective θ* who pushes the arm when its motion displeases
/// them.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <phri/features/feature.hpp>
#include <phri/features/feature_set.hpp>
#include <phri/messages/arm.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/person_model.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/schema.hpp>
#include <phri/util/utime_gate.hpp>

namespace phri {

/// How the person decides each push.
enum class PersonStyle {
  /// The first model (docs/results.md, "the old person"): the steepest-descent wrench at the
  /// hand corrupted by set noise ranges, a 3 s cooldown and at most `max_pushes_per_plan`.
  kWrench,
  /// A person of a population estimated from real pushes (PersonModel; phri calibrate-people):
  /// efficiency, ignored direction, magnitude, first push, gaps and stopping drawn from it.
  kCalibrated,
};

/// "wrench" or "calibrated"; throws InputError naming `where` otherwise.
PersonStyle parsePersonStyle(const std::string& text, const std::string& where);
const char* toString(PersonStyle style);

struct SimulatedHumanConfig {
  /// The person's true weights θ* by feature name, over the task's per-configuration features
  /// (table, cup, human, laptop, origin); the robot may know other features or fewer.
  std::map<std::string, double> theta_star;
  /// They accept the motion while c(q) = Σ θ*_i φ_i(q) stays at or below this over what they
  /// see: the arm now and the published plan `lookahead` s ahead.
  double acceptable_cost = 0.0;
  double lookahead = 2.0;         ///< s
  double lookahead_step = 0.25;   ///< s between the plan samples they look at
  double push_duration = 1.0;     ///< s, force profile F·sin²(πt/T)
  double force = 15.0;            ///< peak force, N
  /// m: a purely rotational wish gets a torque of force·lever (a hand twisting the gripper;
  /// 15 N × 0.25 m ≈ 4 N·m, enough to show on the wrist joints above their 1.5 N·m threshold).
  double lever = 0.25;
  /// 1: always the best direction; lower: Gaussian direction noise of std (1 − skill) per
  /// wrench component before normalising (the person's rationality).
  double skill = 0.9;
  double magnitude_noise = 0.1;   ///< relative std of the peak force
  double cooldown = 3.0;          ///< s after letting go before judging again
  int max_pushes_per_plan = 3;
  std::string link = "j2s7s300_end_effector";     ///< where the hand goes
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< in that link's frame, m
  double wrench_hold = 0.05;      ///< s each published wrench lasts unless replaced
  uint64_t seed = 1;

  PersonStyle style = PersonStyle::kWrench;
  /// kCalibrated: the person's population and traits (required then).
  std::optional<PersonModel> person;
  /// kCalibrated: an accidental bump rather than a correction (θ* may then be empty).
  bool accidental = false;
  /// kCalibrated: whether the person also stops (or never starts) once the motion is within
  /// `acceptable_cost`. Off by default: in the pilot recordings people went on correcting after
  /// the authors' learner had already saturated (docs/results.md, "When people stop"), so the
  /// fitted per-push stop probability alone decides when they stop.
  bool stops_when_content = false;
  /// kCalibrated: the deformation through which the person's steepest descent is taken, with
  /// the μ of the torque sign this arm reports (the β-estimator's).
  int deformation_window = 5;
  double deformation_mu = 0.01;

  /// The keys of deploy/config/human_sim.yaml for how the person pushes (util/schema.hpp). The
  /// objective (theta_star, acceptable_cost) is the service's: a preset's, then the file's.
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("lookahead", lookahead, nonNegative());
    v("lookahead_step", lookahead_step, positive());
    v("push_duration", push_duration, positive());
    v("force", force, nonNegative());
    v("lever", lever, positive());
    v("skill", skill, nonNegative() & atMost(1.0));
    v("magnitude_noise", magnitude_noise, nonNegative());
    v("cooldown", cooldown, nonNegative());
    v("max_pushes_per_plan", max_pushes_per_plan, nonNegative());
    v("link", link, nonEmpty());
    v("point", point);
    v("wrench_hold", wrench_hold, positive());
    v("seed", seed);
    v.parsed("person_model", style, parsePersonStyle);
    v("accidental", accidental);
    v("stops_when_content", stops_when_content);
    v("deformation_mu", deformation_mu, nonZero());
  }
};

/// The person of Bobu et al. (2018), Method: a human who has a true objective θ* — possibly over
/// features the robot does not have (the misspecified case) — and physically corrects the robot
/// when its motion is worse than they accept. Each push is ≈1 s of smooth force at the end
/// effector along the steepest descent of their cost c(q) = Σ θ*_i φ_i(q) with respect to the
/// hand's position and orientation (the wrench that, for any positive-definite compliance,
/// moves the arm to lower c first), corrupted by seeded noise that models their skill.
/// Decisions use the ARM_STATUS utime only, so a seed fixes every push.
///
/// With PersonStyle::kCalibrated the push is instead drawn from a PersonModel fitted to real
/// people: its direction relative to the steepest descent of c through the deformation
/// (∂Σθ*_iΦ_i(ξ_R + μA⁻¹u)/∂u, the direction of eq. 1's most likely push), its size
/// ‖u_H‖, the first push's time, the gaps and when the person stops. The joint torque u the
/// person means is made by the least-squares hand wrench w (Jᵀw = u, minus the one direction a
/// hand cannot push: the wrench-null space of the 7-DOF arm, < 1 % of a real push's energy in
/// the median).
class SimulatedHuman {
 public:
  /// `features` must hold every feature named in θ* (throws InputError otherwise, or when one is
  /// not a per-configuration feature, or a parameter is out of range).
  SimulatedHuman(const FeatureSet& features, SimulatedHumanConfig config);

  /// The plan the robot published (what the person expects the arm to do).
  void setPlan(const TimedPlan& plan);
  /// Watches one ARM_STATUS sample; returns the wrench to apply now while pushing. Samples of the
  /// wrong size, non-finite, stale or far in the future (UtimeGate) are ignored.
  std::optional<TimedWrench> observe(const ArmStatus& status);

  struct Push {
    int64_t start_utime = 0;
    int64_t plan_id = -1;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< peak, world, N
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< peak, world, N·m
    double cost = 0.0;                                 ///< the displeasing c that caused it
    double duration = 1.0;                             ///< s of the force profile
  };
  /// Why the last observe() ignored its sample, if it did.
  const std::optional<std::string>& ignored() const { return ignored_; }
  const std::vector<Push>& pushes() const { return pushes_; }
  bool pushing() const { return pushing_; }
  /// kCalibrated: the person has stopped correcting for this task (until a plan to another goal).
  bool stopped() const { return stopped_; }

  /// c(q) = Σ θ*_i φ_i(q).
  double cost(const Eigen::VectorXd& q);
  /// ∂c/∂p (world, per m) and ∂c/∂ω (world small rotation of the feature frame, per rad).
  Eigen::Matrix<double, 6, 1> costGradient(const Eigen::VectorXd& q);
  /// The unit steepest-descent wrench direction [force; torque/lever] at q, noise free.
  Eigen::Matrix<double, 6, 1> bestDirection(const Eigen::VectorXd& q);

 private:
  double cost(const FrameSample& sample) const;
  void startPush(const ArmStatus& status, const Eigen::VectorXd& worst_q, double worst_cost);
  void startCalibratedPush(const ArmStatus& status, double worst_cost);
  /// Records a push that starts now with this peak wrench and profile length.
  void beginPush(const ArmStatus& status, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double cost,
                 double duration);
  /// The joint torque the person means for a push peaking at `peak_time` (trajectory time):
  /// steepest descent through the deformation there, in u-space.
  std::optional<Eigen::VectorXd> intendedTorque(double peak_time);
  bool calibrated() const { return config_.style == PersonStyle::kCalibrated; }
  void startTask();
  TimedWrench wrench(const ArmStatus& status, double scale);

  FeatureSet features_;
  SimulatedHumanConfig config_;
  std::vector<std::pair<const ConfigurationFeature*, double>> terms_;  // owned by features_
  std::optional<TimedPlan> plan_;
  std::mt19937_64 rng_;
  std::vector<Push> pushes_;
  bool pushing_ = false;
  int64_t seq_ = 0;
  int64_t calm_until_ = 0;
  UtimeGate clock_;
  std::optional<std::string> ignored_;
  std::map<int64_t, int> pushes_per_plan_;
  // kCalibrated
  ForwardKinematics fk_;
  std::optional<TrajectoryDeformation> deformation_;
  Jacobian jacobian_;
  bool stopped_ = false;
  double first_push_time_ = 0.0;    // s of trajectory time
  int64_t next_push_utime_ = 0;
};

}  // namespace phri
