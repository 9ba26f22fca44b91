#pragma once
/// @file
/// Signed distances between a robot and its scene (and between the robot's own links),
/// linearised in the joints: the collision model of TrajOpt (Schulman et al., "Motion planning
/// with sequential convex optimization and convex collision checking", IJRR 2014, section 4:
/// sd(A(q), O) ≈ sd(A(q₀), O) + n̂ᵀ J_pA(q₀) (q − q₀), eq. 17–18).
///
/// Robot shapes are capsules (a URDF cylinder becomes the capsule of the same axis and radius,
/// a sphere a capsule of length zero): the JACO's links are cylinders with spheres of the same
/// radius at the joints, so the capsule is the link's own shape. Robot–scene distances to boxes,
/// spheres and cylinders are closed forms (capsule_distance.hpp); FCL gives the scene objects'
/// bounding boxes and is the tests' reference. libccd's GJK/EPA, which FCL uses for cylinders,
/// cost ×6–20 per pair and up to 102 ms for one degenerate call (docs/benchmarks.md, "Posts").
/// Robot–robot distances are the closed form of two capsules (segment–segment distance minus
/// radii): FCL's EPA took up to 300 ms for one penetrating sphere–cylinder pair and its
/// independent GJK solver aborts on penetration (measured, FCL 0.7).

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <phri/robot/forward_kinematics.hpp>
#include <phri/robot/robot_model.hpp>
#include <phri/robot/scene.hpp>

namespace phri {

struct CollisionOptions {
  /// Pairs farther apart than this (lower bound from bounding boxes) are not measured, m.
  /// Must exceed every margin the caller will use (TrajOpt's d_check).
  double check_distance = 0.10;
  /// The same for robot–robot pairs: links next-but-one are always a few cm apart by design,
  /// so a short reach keeps them out of the subproblems until they matter.
  double self_check_distance = 0.03;
  /// Also check non-adjacent pairs of the robot's own links.
  bool self_collision = true;
};

/// One measured pair at one configuration: signed distance (negative in penetration) and its
/// gradient with respect to the configuration.
struct Contact {
  int pair = -1;              ///< index into CollisionChecker::pairs()
  double distance = 0.0;      ///< m
  Eigen::VectorXd gradient;   ///< ∂distance/∂q, size dof
};

/// A pair of shapes the checker measures: a robot capsule against a scene object, or two
/// capsules on non-adjacent links (`object` = -1, `other_shape` ≥ 0).
struct CollisionPair {
  int shape = -1;        ///< robot capsule (index into shapes())
  int object = -1;       ///< collision object (index into objects()), or -1 for a self pair
  int other_shape = -1;  ///< the second robot capsule of a self pair
  bool self() const { return object < 0; }
};

/// Smallest signed distances at one configuration, robot–scene and robot–robot, m.
struct Clearance {
  double scene = std::numeric_limits<double>::infinity();
  double self = std::numeric_limits<double>::infinity();
  int scene_pair = -1;  ///< the closest pair of each kind, or -1 when there is none
  int self_pair = -1;
};

/// FCL geometry of a robot and its scene's collision objects, with the distance queries the
/// planner needs. Links that no joint moves (the base) are not checked against the scene: they
/// stand on it by design. Not thread-safe; use one per thread.
class CollisionChecker {
 public:
  CollisionChecker(const RobotModel& robot, const Scene& scene, CollisionOptions options = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  const RobotModel& robot() const { return robot_; }
  const CollisionOptions& options() const { return options_; }
  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  /// A robot capsule: its link and, in the link frame, its axis end points and radius.
  struct Capsule {
    int link = -1;
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  const std::vector<Capsule>& shapes() const { return shapes_; }
  /// The scene objects with `collision: true`, in scene order.
  const std::vector<SceneObject>& objects() const { return objects_; }
  /// "j2s7s300_link_7 / table" for pair `index`.
  std::string describe(int index) const;
  /// Upper bounds on how far any point of capsule `shape` moves per unit of each joint
  /// (m/rad, or m/m for a prismatic joint), size dof; zero for joints that do not move it.
  const Eigen::VectorXd& motionRadii(int shape) const { return motion_radii_.at(shape); }
  /// Upper bounds on how fast the distance of pair `index` can change per unit of each joint:
  /// its capsule's motion radii against the scene; for a self pair, each capsule's radii for
  /// the joints that move it and not the other capsule (a joint above both moves them as one
  /// body, and distance does not depend on the frame it is measured in).
  const Eigen::VectorXd& pairMotionRadii(int index) const { return pair_motion_radii_.at(index); }
  /// At q, each joint's lever arm on capsule `shape`: the distance from the joint's axis to the
  /// capsule's farthest point (1 for a prismatic joint), so no point of the capsule moves faster
  /// than arm_j per unit of joint j there; at most motionRadii. It grows along a motion at most
  /// as fast as the joints below j move the capsule. checkMotion bounds the near pairs' rates
  /// with it.
  Eigen::VectorXd leverArms(const Eigen::VectorXd& q, int shape);

  /// Every pair closer than its check distance at q, with gradients when `with_gradients`,
  /// and every pair in `also` (sorted pair indices) however far. Returns the smallest signed
  /// distance over all pairs (check_distance when none is closer).
  double contacts(const Eigen::VectorXd& q, std::vector<Contact>& out, bool with_gradients,
                  const std::vector<int>& also = {});
  /// The smallest signed distances at q over every pair. With caps, a kind whose distance is
  /// at least its cap reports the cap (pairs whose bounding boxes are that far apart are not
  /// measured): callers that only act on small distances skip the far pairs.
  Clearance clearance(const Eigen::VectorXd& q, double scene_cap = std::numeric_limits<double>::infinity(),
                      double self_cap = std::numeric_limits<double>::infinity());

  /// Checks the straight joint-space motion q(s) = (1 − s) q0 + s q1 for s from `from` to 1 by
  /// conservative advancement (Mirtich, "Impulse-based dynamic simulation of rigid body
  /// systems", PhD thesis, UC Berkeley 1996, ch. 3): no point of capsule c moves faster than
  /// v_c = Σ_j motionRadii(c)_j |q1_j − q0_j| per unit s, so a pair's distance changes at most
  /// at its rate (pairMotionRadii: v_c against the static scene; between two capsules, the
  /// joints that move one relative to the other), and the next configuration is as far as
  /// every pair's distance above its margin allows. A near pair's rate is also bounded from its
  /// lever arms at the configuration (leverArms), which grow at most as the joints below each
  /// joint move the capsule, and the longer of the two steps is taken. Exact up to
  /// `resolution` metres of motion; stops at the first configuration inside a margin.
  struct MotionCheck {
    bool clear = true;
    double s = 1.0;       ///< where a margin is violated, when not clear
    int pair = -1;        ///< the pair that violates it
    double scene = 0.0;   ///< smallest robot–scene distance measured (capped), m
    double self = 0.0;    ///< smallest robot–robot distance measured (capped), m
    int configurations = 0;
  };
  struct MotionCheckOptions {
    double scene_margin = 0.02, self_margin = 0.01;  ///< m
    /// No pair moves more than this bound of motion between two configurations, m; pairs
    /// farther than their margin plus this are bounded from their boxes, not measured.
    double max_motion = 0.03;
    double resolution = 1e-4;  ///< m of motion: a smaller violation may be stepped over
  };
  MotionCheck checkMotion(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double from,
                          const MotionCheckOptions& options);

  /// Sub-steps for the segment q0 → q1 so that no capsule end moves more than `step` m
  /// between checks (measured at the segment's ends).
  int substeps(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double step);
  /// The same for every segment of a path (rows of `waypoints`), each waypoint placed once.
  std::vector<int> substepCounts(const Eigen::MatrixXd& waypoints, double step);

 private:
  struct Impl;
  /// Poses every robot capsule for configuration q.
  void place(const Eigen::VectorXd& q);
  /// Signed distance of a pair at the placed configuration, with the witness points on each
  /// body's surface side and the unit normal that separates them (pointing toward the first).
  double measure(const CollisionPair& pair, Eigen::Vector3d& point_a, Eigen::Vector3d& point_b,
                 Eigen::Vector3d& normal);
  /// The square of the gap between a pair's axis-aligned boxes (m²): the gap is a lower bound
  /// of the pair's distance when positive.
  double squaredBoxGap(const CollisionPair& pair) const;
  /// True when the pair's bounding boxes prove it at least `distance` apart. Their gap bounds
  /// the signed distance from below only when positive: overlapping boxes (gap 0) may hide any
  /// depth inside an obstacle, so a pair is never skipped for them, whatever `distance` is.
  bool boxesFartherThan(const CollisionPair& pair, double distance) const;
  /// boxesFartherThan's rule from a pair's squared box gap at hand.
  static bool gapProvesFarther(double squared_gap, double distance);
  /// For a motion by |Δq| = dq per unit s, per pair: the configuration-free bound on how fast
  /// its distance changes (pairMotionRadii · dq), and how fast a bound from the lever arms at one
  /// configuration can grow along it.
  struct MotionRates {
    std::vector<double> rate, growth;
  };
  MotionRates motionRates(const Eigen::VectorXd& dq) const;
  /// leverArms at the placed configuration.
  void placedLeverArms(int shape, Eigen::VectorXd& arms);
  /// substeps() from the capsule axes `a`, `b` of the first configuration to the placed one.
  int substepsFrom(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double step) const;

  const RobotModel& robot_;
  CollisionOptions options_;
  ForwardKinematics fk_;
  std::unique_ptr<Impl> impl_;
  std::vector<Capsule> shapes_;
  std::vector<SceneObject> objects_;
  std::vector<CollisionPair> pairs_;
  std::vector<Eigen::VectorXd> motion_radii_;  // per shape
  std::vector<Eigen::VectorXd> pair_motion_radii_;  // per pair
  std::vector<Eigen::Vector3d> world_a_, world_b_;  // placed capsule axes
  std::vector<Eigen::Vector3d> axis_direction_, axis_point_;  // placed joint axes (placedLeverArms)
  bool axes_placed_ = false;
  Jacobian jacobian_a_, jacobian_b_;
};

}  // namespace phri
