#include <phri/planning/collision.hpp>

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <phri/planning/capsule_distance.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

/// Closest points of segments [p0,p1] and [q0,q1] (Ericson, Real-Time Collision Detection, 5.1.9).
void closestSegmentPoints(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                          const Eigen::Vector3d& q1, Eigen::Vector3d& a, Eigen::Vector3d& b) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double aa = d1.squaredNorm(), ee = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-14;
  double s = 0.0, t = 0.0;
  if (aa <= kTiny && ee <= kTiny) {
    s = t = 0.0;
  } else if (aa <= kTiny) {
    t = std::clamp(f / ee, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (ee <= kTiny) {
      s = std::clamp(-c / aa, 0.0, 1.0);
    } else {
      const double bb = d1.dot(d2), denom = aa * ee - bb * bb;
      s = denom > kTiny ? std::clamp((bb * f - c * ee) / denom, 0.0, 1.0) : 0.0;
      t = (bb * s + f) / ee;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / aa, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((bb - c) / aa, 0.0, 1.0);
      }
    }
  }
  a = p0 + s * d1;
  b = q0 + t * d2;
}

std::shared_ptr<fcl::CollisionGeometryd> objectGeometry(const SceneObject& object) {
  switch (object.shape) {
    case SceneObject::Shape::kBox:
      return std::make_shared<fcl::Boxd>(2.0 * object.half_extents);
    case SceneObject::Shape::kCylinder:
      return std::make_shared<fcl::Cylinderd>(object.radius, object.length);
    case SceneObject::Shape::kSphere:
      return std::make_shared<fcl::Sphered>(object.radius);
    case SceneObject::Shape::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

struct CollisionChecker::Impl {
  std::vector<Eigen::AlignedBox3d> object_boxes;
  std::vector<Eigen::AlignedBox3d> capsule_boxes;
};

CollisionChecker::CollisionChecker(const RobotModel& robot, const Scene& scene, CollisionOptions options)
    : robot_(robot), options_(options), fk_(robot), impl_(std::make_unique<Impl>()) {
  if (!(options_.check_distance > 0.0) || !(options_.self_check_distance > 0.0)) {
    throw InputError("collision check distances", "must be positive");
  }
  for (int l = 0; l < robot.numLinks(); ++l) {
    for (const CollisionShape& shape : robot.link(l).collisions) {
      Capsule capsule;
      capsule.link = l;
      const Eigen::Vector3d half_axis = shape.origin.linear().col(2) * (0.5 * shape.length);
      switch (shape.kind) {
        case CollisionShape::Kind::kCylinder:
          capsule.radius = shape.radius;
          capsule.a = shape.origin.translation() - half_axis;
          capsule.b = shape.origin.translation() + half_axis;
          break;
        case CollisionShape::Kind::kSphere:
          capsule.radius = shape.radius;
          capsule.a = capsule.b = shape.origin.translation();
          break;
        case CollisionShape::Kind::kBox:
          // The capsule that holds the box: axis along its longest side.
          {
            Eigen::Index longest = 0;
            const Eigen::Vector3d h = 0.5 * shape.box_size;
            h.maxCoeff(&longest);
            const int i = (longest + 1) % 3, j = (longest + 2) % 3;
            capsule.radius = std::hypot(h[i], h[j]);
            const Eigen::Vector3d along = shape.origin.linear().col(longest) * std::max(0.0, h[longest] - capsule.radius);
            capsule.a = shape.origin.translation() - along;
            capsule.b = shape.origin.translation() + along;
          }
          break;
      }
      shapes_.push_back(capsule);
    }
  }
  for (const SceneObject& object : scene.objects) {
    if (!object.collision || object.shape == SceneObject::Shape::kNone) continue;
    objects_.push_back(object);
    // FCL's bounding box of the object in the world, for the broad phase (squaredBoxGap).
    fcl::CollisionObjectd fcl_object(objectGeometry(object), fcl::Transform3d(object.pose.matrix()));
    fcl_object.computeAABB();
    const auto& box = fcl_object.getAABB();
    impl_->object_boxes.emplace_back(box.min_, box.max_);
  }
  impl_->capsule_boxes.resize(shapes_.size());

  // Static links (no movable joint above them) stand on the scene by design.
  const auto moving = [&](int link) { return !robot.movableAncestors(link).empty(); };
  for (int s = 0; s < static_cast<int>(shapes_.size()); ++s) {
    const int link = shapes_[s].link;
    if (!moving(link)) continue;
    for (int o = 0; o < static_cast<int>(objects_.size()); ++o) pairs_.push_back({s, o, -1});
  }
  if (options_.self_collision) {
    for (int s = 0; s < static_cast<int>(shapes_.size()); ++s) {
      for (int t = s + 1; t < static_cast<int>(shapes_.size()); ++t) {
        const int a = shapes_[s].link, b = shapes_[t].link;
        if (a == b || robot.adjacent(a, b) || (!moving(a) && !moving(b))) continue;
        pairs_.push_back({s, -1, t});
      }
    }
  }

  // Motion radii: a point of a capsule on link l lies at most (its distance from l's frame)
  // + (the joint offsets between l and joint j) from joint j's axis, whatever the
  // configuration, so it moves at most that far per radian of j. A prismatic joint moves it
  // 1 m per m and moves it farther from the axes above by up to its travel.
  for (const Capsule& capsule : shapes_) {
    Eigen::VectorXd radii = Eigen::VectorXd::Zero(robot.dof());
    double radius = std::max(capsule.a.norm(), capsule.b.norm()) + capsule.radius;
    for (int link = capsule.link; robot.link(link).parent_joint >= 0;) {
      const Joint& joint = robot.joint(robot.link(link).parent_joint);
      if (joint.type == JointType::kPrismatic) {
        radii[joint.q_index] = 1.0;
        radius += std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
      } else if (joint.q_index >= 0) {
        radii[joint.q_index] = radius;
      }
      radius += joint.origin.translation().norm();
      link = joint.parent_link;
    }
    motion_radii_.push_back(radii);
  }
  for (const CollisionPair& pair : pairs_) {
    if (!pair.self()) {
      pair_motion_radii_.push_back(motion_radii_[pair.shape]);
      continue;
    }
    // Joints above both links move the two capsules as one body: only the others count.
    const int a = shapes_[pair.shape].link, b = shapes_[pair.other_shape].link;
    Eigen::VectorXd radii = motion_radii_[pair.shape] + motion_radii_[pair.other_shape];
    const std::vector<int>& above_a = robot.movableAncestors(a);
    for (int j : robot.movableAncestors(b)) {
      if (std::find(above_a.begin(), above_a.end(), j) != above_a.end()) radii[j] = 0.0;
    }
    pair_motion_radii_.push_back(std::move(radii));
  }
  world_a_.resize(shapes_.size());
  world_b_.resize(shapes_.size());
  axis_direction_.resize(robot.dof());
  axis_point_.resize(robot.dof());
}

CollisionChecker::~CollisionChecker() = default;

std::string CollisionChecker::describe(int index) const {
  const CollisionPair& pair = pairs_.at(index);
  const std::string first = robot_.link(shapes_[pair.shape].link).name;
  const std::string second = pair.self() ? robot_.link(shapes_[pair.other_shape].link).name : objects_[pair.object].name;
  return first + " / " + second;
}

void CollisionChecker::place(const Eigen::VectorXd& q) {
  fk_.update(q);
  axes_placed_ = false;
  for (size_t s = 0; s < shapes_.size(); ++s) {
    const Capsule& capsule = shapes_[s];
    const Eigen::Isometry3d& pose = fk_.linkPose(capsule.link);
    world_a_[s] = pose * capsule.a;
    world_b_[s] = pose * capsule.b;
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(capsule.radius);
    impl_->capsule_boxes[s] = Eigen::AlignedBox3d(world_a_[s].cwiseMin(world_b_[s]) - r, world_a_[s].cwiseMax(world_b_[s]) + r);
  }
}

double CollisionChecker::squaredBoxGap(const CollisionPair& pair) const {
  const Eigen::AlignedBox3d& a = impl_->capsule_boxes[pair.shape];
  const Eigen::AlignedBox3d& b = pair.self() ? impl_->capsule_boxes[pair.other_shape] : impl_->object_boxes[pair.object];
  return (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0).squaredNorm();
}

bool CollisionChecker::gapProvesFarther(double squared_gap, double distance) {
  // Compared squared: this runs for every pair at every configuration, most of them far.
  return squared_gap > 0.0 && (distance <= 0.0 || squared_gap >= distance * distance);
}

bool CollisionChecker::boxesFartherThan(const CollisionPair& pair, double distance) const {
  return gapProvesFarther(squaredBoxGap(pair), distance);
}

double CollisionChecker::measure(const CollisionPair& pair, Eigen::Vector3d& point_a, Eigen::Vector3d& point_b,
                                 Eigen::Vector3d& normal) {
  const int s = pair.shape;
  if (pair.self()) {
    const int t = pair.other_shape;
    closestSegmentPoints(world_a_[s], world_b_[s], world_a_[t], world_b_[t], point_a, point_b);
    const Eigen::Vector3d gap = point_a - point_b;
    const double centre_distance = gap.norm();
    normal = centre_distance > 1e-12 ? Eigen::Vector3d(gap / centre_distance)
                                     : anyPerpendicular(world_b_[s] - world_a_[s]);
    return centre_distance - shapes_[s].radius - shapes_[t].radius;
  }
  const SceneObject& object = objects_[pair.object];
  const ShapeDistance d =
      object.shape == SceneObject::Shape::kBox
          ? capsuleBoxDistance(world_a_[s], world_b_[s], shapes_[s].radius, object.pose, object.half_extents)
      : object.shape == SceneObject::Shape::kSphere
          ? capsuleSphereDistance(world_a_[s], world_b_[s], shapes_[s].radius, object.pose.translation(), object.radius)
          : capsuleCylinderDistance(world_a_[s], world_b_[s], shapes_[s].radius, object.pose, object.radius,
                                    object.length);
  point_a = d.on_capsule;
  point_b = d.on_object;
  normal = d.normal;
  return d.distance;
}

double CollisionChecker::contacts(const Eigen::VectorXd& q, std::vector<Contact>& out, bool with_gradients,
                                  const std::vector<int>& also) {
  out.clear();
  place(q);
  double closest = options_.check_distance;
  Eigen::Vector3d point_a, point_b, normal;
  auto next_also = also.begin();
  for (int p = 0; p < static_cast<int>(pairs_.size()); ++p) {
    const CollisionPair& pair = pairs_[p];
    const bool always = next_also != also.end() && *next_also == p;
    if (always) ++next_also;
    const double reach = pair.self() ? options_.self_check_distance : options_.check_distance;
    if (!always && boxesFartherThan(pair, reach)) continue;
    const double distance = measure(pair, point_a, point_b, normal);
    if (!always && distance >= reach) continue;
    closest = std::min(closest, distance);
    Contact contact;
    contact.pair = p;
    contact.distance = distance;
    if (with_gradients) {
      // d(sd)/dq = n̂ᵀ (J_A(p_A) − J_B(p_B)); any point on the normal line gives the same value.
      fk_.worldPointJacobian(shapes_[pair.shape].link, point_a, jacobian_a_);
      contact.gradient = (normal.transpose() * jacobian_a_.topRows<3>()).transpose();
      if (pair.self()) {
        fk_.worldPointJacobian(shapes_[pair.other_shape].link, point_b, jacobian_b_);
        contact.gradient -= (normal.transpose() * jacobian_b_.topRows<3>()).transpose();
      }
    }
    out.push_back(std::move(contact));
  }
  return closest;
}

Clearance CollisionChecker::clearance(const Eigen::VectorXd& q, double scene_cap, double self_cap) {
  place(q);
  Clearance result;
  result.scene = scene_cap;
  result.self = self_cap;
  Eigen::Vector3d point_a, point_b, normal;
  for (int p = 0; p < static_cast<int>(pairs_.size()); ++p) {
    const CollisionPair& pair = pairs_[p];
    double& closest = pair.self() ? result.self : result.scene;
    int& which = pair.self() ? result.self_pair : result.scene_pair;
    if (boxesFartherThan(pair, closest)) continue;
    const double distance = measure(pair, point_a, point_b, normal);
    if (distance < closest) {
      closest = distance;
      which = p;
    }
  }
  return result;
}

namespace {

/// The Δs within which a distance `gap` above its margin cannot be used up when it shrinks at
/// most at v0 + v1·Δs per unit s: v0 Δs + v1 Δs²/2 ≤ gap.
double advancement(double gap, double v0, double v1) {
  const double denominator = v0 + std::sqrt(v0 * v0 + 2.0 * v1 * gap);
  return denominator > 0.0 ? 2.0 * gap / denominator : std::numeric_limits<double>::infinity();
}

/// Σ_j dq_j (a_j + b_j) over the joints that move a pair's capsules apart (its pairMotionRadii
/// `joints` are non-zero there); `b` is the second capsule's, null for a robot–scene pair.
double overPairJoints(const Eigen::VectorXd& joints, const Eigen::VectorXd& dq, const Eigen::VectorXd& a,
                      const Eigen::VectorXd* b) {
  double sum = 0.0;
  for (int j = 0; j < dq.size(); ++j) {
    if (joints[j] != 0.0) sum += dq[j] * (a[j] + (b ? (*b)[j] : 0.0));
  }
  return sum;
}

}  // namespace

Eigen::VectorXd CollisionChecker::leverArms(const Eigen::VectorXd& q, int shape) {
  place(q);
  Eigen::VectorXd arms;
  placedLeverArms(shape, arms);
  return arms;
}

void CollisionChecker::placedLeverArms(int shape, Eigen::VectorXd& arms) {
  if (!axes_placed_) {
    for (int j = 0; j < robot_.dof(); ++j) {
      const Joint& joint = robot_.movableJoint(j);
      const Eigen::Isometry3d& frame = fk_.linkPose(joint.child_link);  // on the axis, which it keeps
      axis_direction_[j] = frame.linear() * joint.axis;
      axis_point_[j] = frame.translation();
    }
    axes_placed_ = true;
  }
  const Capsule& capsule = shapes_[shape];
  arms.setZero(robot_.dof());
  for (int j : robot_.movableAncestors(capsule.link)) {
    if (robot_.movableJoint(j).type == JointType::kPrismatic) {
      arms[j] = 1.0;
      continue;
    }
    // A point's distance from the axis, |u × (p − o)|, is largest at an end of the capsule's axis.
    const Eigen::Vector3d& u = axis_direction_[j];
    const double squared = std::max(u.cross(world_a_[shape] - axis_point_[j]).squaredNorm(),
                                    u.cross(world_b_[shape] - axis_point_[j]).squaredNorm());
    arms[j] = std::sqrt(squared) + capsule.radius;
  }
}

CollisionChecker::MotionRates CollisionChecker::motionRates(const Eigen::VectorXd& dq) const {
  // How fast a point's distance from each joint's axis can grow: only the joints below that
  // joint move the point relative to its axis.
  std::vector<Eigen::VectorXd> arm_growth(shapes_.size(), Eigen::VectorXd::Zero(dq.size()));
  for (size_t c = 0; c < shapes_.size(); ++c) {
    const std::vector<int>& above = robot_.movableAncestors(shapes_[c].link);
    double below = 0.0;
    for (auto j = above.rbegin(); j != above.rend(); ++j) {
      arm_growth[c][*j] = below;
      below += motion_radii_[c][*j] * dq[*j];
    }
  }
  MotionRates rates;
  rates.rate.resize(pairs_.size());
  rates.growth.resize(pairs_.size());
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const CollisionPair& pair = pairs_[p];
    rates.rate[p] = pair_motion_radii_[p].dot(dq);
    rates.growth[p] = overPairJoints(pair_motion_radii_[p], dq, arm_growth[pair.shape],
                                     pair.self() ? &arm_growth[pair.other_shape] : nullptr);
  }
  return rates;
}

CollisionChecker::MotionCheck CollisionChecker::checkMotion(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                                            double from, const MotionCheckOptions& o) {
  const Eigen::VectorXd dq = (q1 - q0).cwiseAbs();
  const MotionRates rates = motionRates(dq);
  std::vector<Eigen::VectorXd> arms(shapes_.size());
  std::vector<char> arms_placed(shapes_.size());
  const auto placedArms = [&](int shape) -> const Eigen::VectorXd& {
    if (!arms_placed[shape]) placedLeverArms(shape, arms[shape]), arms_placed[shape] = 1;
    return arms[shape];
  };
  // A pair's rate at the placed configuration, from its joints' lever arms there.
  const auto placedRate = [&](int p) {
    const CollisionPair& pair = pairs_[p];
    return overPairJoints(pair_motion_radii_[p], dq, placedArms(pair.shape),
                          pair.self() ? &placedArms(pair.other_shape) : nullptr);
  };
  MotionCheck check;
  check.scene = o.scene_margin + o.max_motion;
  check.self = o.self_margin + o.max_motion;
  Eigen::Vector3d point_a, point_b, normal;
  for (double s = from;;) {
    place((1.0 - s) * q0 + s * q1);
    std::fill(arms_placed.begin(), arms_placed.end(), 0);
    ++check.configurations;
    double step = 1.0 - s;  // in s
    for (int p = 0; p < static_cast<int>(pairs_.size()); ++p) {
      const CollisionPair& pair = pairs_[p];
      const double margin = pair.self() ? o.self_margin : o.scene_margin;
      const double rate = rates.rate[p];
      // Beyond margin + max_motion the box bound is as good as the distance. A margin inside an
      // obstacle (a way out of it keeps the start's depth) still measures the pairs inside.
      const double squared_gap = squaredBoxGap(pair);
      if (gapProvesFarther(squared_gap, margin + o.max_motion)) {
        if (rate > 0.0) step = std::min(step, std::clamp(std::sqrt(squared_gap) - margin, o.resolution, o.max_motion) / rate);
        continue;
      }
      const double distance = measure(pair, point_a, point_b, normal);
      double& closest = pair.self() ? check.self : check.scene;
      closest = std::min(closest, distance);
      if (distance < margin) {
        check.clear = false;
        check.s = s;
        check.pair = p;
        return check;
      }
      if (!(rate > 0.0)) continue;
      const double gap = std::clamp(distance - margin, o.resolution, o.max_motion);
      if (gap / rate >= step) continue;
      // This pair limits the step: bound its rate by the lever arms at this configuration too
      // (about 0.6 of the configuration-free radii), which grow at most at rates.growth.
      step = std::min(step, std::max(gap / rate, advancement(gap, placedRate(p), rates.growth[p])));
    }
    if (s >= 1.0) return check;
    s = std::min(1.0, s + step);
  }
}

int CollisionChecker::substeps(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double step) {
  // The largest displacement of any capsule end between the two configurations: an estimate of
  // the motion in between (checkMotion bounds it rigorously with the motion radii).
  place(q0);
  std::vector<Eigen::Vector3d> a = world_a_, b = world_b_;
  place(q1);
  return substepsFrom(a, b, step);
}

std::vector<int> CollisionChecker::substepCounts(const Eigen::MatrixXd& waypoints, double step) {
  std::vector<int> counts(std::max<Eigen::Index>(waypoints.rows() - 1, 0));
  if (counts.empty()) return counts;
  place(waypoints.row(0).transpose());
  std::vector<Eigen::Vector3d> a = world_a_, b = world_b_;
  for (size_t t = 0; t < counts.size(); ++t) {
    place(waypoints.row(static_cast<Eigen::Index>(t) + 1).transpose());
    counts[t] = substepsFrom(a, b, step);
    a = world_a_, b = world_b_;
  }
  return counts;
}

int CollisionChecker::substepsFrom(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                   double step) const {
  double moved = 0.0;
  for (size_t s = 0; s < shapes_.size(); ++s) {
    moved = std::max({moved, (world_a_[s] - a[s]).norm(), (world_b_[s] - b[s]).norm()});
  }
  return std::max(1, static_cast<int>(std::ceil(moved / step)));
}

}  // namespace phri
