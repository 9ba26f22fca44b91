// Tests of the closed-form capsule distances (common/planning/capsule_distance) against FCL's
// GJK/EPA, which the planner used before, and of their normals against finite differences.
#include <gtest/gtest.h>

#include <fcl/fcl.h>

#include <cmath>
#include <optional>
#include <random>

#include <phri/planning/capsule_distance.hpp>

namespace phri {
namespace {

/// FCL's signed distance of the capsule p0–p1 (radius r) to `object` placed at `pose`.
double fclCapsuleDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r,
                          std::shared_ptr<fcl::CollisionGeometryd> object, const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d axis = p1 - p0;
  Eigen::Isometry3d capsule_pose = Eigen::Isometry3d::Identity();
  capsule_pose.translation() = 0.5 * (p0 + p1);
  capsule_pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(r, axis.norm()), fcl::Transform3d(capsule_pose.matrix()));
  fcl::CollisionObjectd body(std::move(object), fcl::Transform3d(pose.matrix()));
  fcl::DistanceRequestd request(true, true);
  fcl::DistanceResultd result;
  fcl::distance(&capsule, &body, request, result);
  return result.min_distance;
}

double fclCapsuleBox(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, const Eigen::Isometry3d& pose,
                     const Eigen::Vector3d& half) {
  return fclCapsuleDistance(p0, p1, r, std::make_shared<fcl::Boxd>(2.0 * half), pose);
}

/// Reference by brute force: the exact point–box distance at 20001 points of the axis.
double sampledCapsuleBox(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, const Eigen::Isometry3d& pose,
                         const Eigen::Vector3d& half) {
  double best = 1e9;
  for (int k = 0; k <= 20000; ++k) {
    const Eigen::Vector3d local = pose.inverse() * Eigen::Vector3d(p0 + (p1 - p0) * (k / 20000.0));
    best = std::min(best, (local - local.cwiseMax(-half).cwiseMin(half)).norm());
  }
  return best - r;
}

/// A random orientation, centred within 10 cm of the origin.
Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
  return pose;
}

struct Case {
  Eigen::Vector3d p0, p1, half;
  double radius;
  Eigen::Isometry3d pose;
};

Case randomCase(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Case c;
  c.half = Eigen::Vector3d(0.05 + 0.2 * std::abs(u(rng)), 0.05 + 0.2 * std::abs(u(rng)), 0.02 + 0.1 * std::abs(u(rng)));
  c.pose = randomPose(rng);
  c.p0 = Eigen::Vector3d(u(rng), u(rng), u(rng)) * spread;
  c.p1 = c.p0 + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.15;
  c.radius = 0.02 + 0.04 * std::abs(u(rng));
  return c;
}

TEST(CapsuleDistance, SeparatedCapsuleBoxIsExactAndMatchesFcl) {
  std::mt19937 rng(3);
  int separated = 0;
  for (int k = 0; k < 400; ++k) {
    const Case c = randomCase(rng, 0.5);
    const ShapeDistance d = capsuleBoxDistance(c.p0, c.p1, c.radius, c.pose, c.half);
    if (d.distance <= 1e-3) continue;
    ++separated;
    // Exact: never above the sampled minimum, and below it only by the sampling step's effect.
    const double sampled = sampledCapsuleBox(c.p0, c.p1, c.radius, c.pose, c.half);
    EXPECT_LE(d.distance, sampled + 1e-12) << "case " << k;
    EXPECT_GT(d.distance, sampled - 1e-7) << "case " << k;
    // FCL's GJK stops within its tolerance, above the true distance.
    EXPECT_NEAR(d.distance, fclCapsuleBox(c.p0, c.p1, c.radius, c.pose, c.half), 5e-5) << "case " << k;
    EXPECT_NEAR((d.on_capsule - d.on_object).norm(), d.distance, 1e-9);
  }
  EXPECT_GT(separated, 200);
}

TEST(CapsuleDistance, PenetratingCapsuleBoxDepthMatchesFclEpa) {
  std::mt19937 rng(5);
  int penetrating = 0;
  for (int k = 0; k < 400; ++k) {
    const Case c = randomCase(rng, 0.15);
    const ShapeDistance d = capsuleBoxDistance(c.p0, c.p1, c.radius, c.pose, c.half);
    if (d.distance >= -1e-3) continue;
    ++penetrating;
    EXPECT_NEAR(d.distance, fclCapsuleBox(c.p0, c.p1, c.radius, c.pose, c.half), 2e-3) << "case " << k;
  }
  EXPECT_GT(penetrating, 100);
}

TEST(CapsuleDistance, NormalIsTheGradientOfTheDistanceUnderTranslation) {
  std::mt19937 rng(9);
  for (int k = 0; k < 200; ++k) {
    const Case c = randomCase(rng, 0.3);
    const ShapeDistance d = capsuleBoxDistance(c.p0, c.p1, c.radius, c.pose, c.half);
    constexpr double h = 1e-6;
    Eigen::Vector3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      numeric[i] = (capsuleBoxDistance(c.p0 + e, c.p1 + e, c.radius, c.pose, c.half).distance -
                    capsuleBoxDistance(c.p0 - e, c.p1 - e, c.radius, c.pose, c.half).distance) / (2 * h);
    }
    EXPECT_LT((numeric - d.normal).norm(), 1e-4) << "case " << k << " distance " << d.distance;
  }
}

double fclCapsuleCylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r, const Eigen::Isometry3d& pose,
                          double cylinder_radius, double length) {
  return fclCapsuleDistance(p0, p1, r, std::make_shared<fcl::Cylinderd>(cylinder_radius, length), pose);
}

/// The exact point–cylinder distance at 20001 points of the axis, minus r; negative inside.
double sampledCapsuleCylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double r,
                              const Eigen::Isometry3d& pose, double cylinder_radius, double length) {
  double best = 1e9;
  for (int k = 0; k <= 20000; ++k) {
    const Eigen::Vector3d p = pose.inverse() * Eigen::Vector3d(p0 + (p1 - p0) * (k / 20000.0));
    const double radial = std::hypot(p.x(), p.y()) - cylinder_radius, axial = std::abs(p.z()) - 0.5 * length;
    best = std::min(best, Eigen::Vector2d(std::max(radial, 0.0), std::max(axial, 0.0)).norm() +
                              std::min(std::max(radial, axial), 0.0));
  }
  return best - r;
}

struct CylinderCase {
  Eigen::Vector3d p0, p1;
  double radius, cylinder_radius, length;
  Eigen::Isometry3d pose;
};

/// A post-like cylinder (3–10 cm radius, 10–60 cm long) anywhere near a link-sized capsule.
CylinderCase randomCylinderCase(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CylinderCase c;
  c.cylinder_radius = 0.03 + 0.07 * std::abs(u(rng));
  c.length = 0.1 + 0.5 * std::abs(u(rng));
  c.pose = randomPose(rng);
  c.p0 = Eigen::Vector3d(u(rng), u(rng), u(rng)) * spread;
  c.p1 = c.p0 + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
  c.radius = 0.02 + 0.04 * std::abs(u(rng));
  return c;
}

ShapeDistance cylinderDistance(const CylinderCase& c, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  return capsuleCylinderDistance(c.p0 + shift, c.p1 + shift, c.radius, c.pose, c.cylinder_radius, c.length);
}

TEST(CapsuleDistance, SeparatedCapsuleCylinderIsExactAndMatchesFcl) {
  std::mt19937 rng(11);
  int apart = 0, overlapping = 0;
  for (int k = 0; k < 600; ++k) {
    const CylinderCase c = randomCylinderCase(rng, 0.4);
    const ShapeDistance d = cylinderDistance(c);
    const double sampled = sampledCapsuleCylinder(c.p0, c.p1, c.radius, c.pose, c.cylinder_radius, c.length);
    if (sampled + c.radius <= 1e-3) continue;  // the axis meets the cylinder (or nearly): next test
    ++apart;
    if (d.distance < 0.0) ++overlapping;  // the capsule overlaps the cylinder, its axis does not
    EXPECT_LE(d.distance, sampled + 1e-12) << "case " << k;
    EXPECT_GT(d.distance, sampled - 1e-6) << "case " << k;
    EXPECT_NEAR(d.distance, fclCapsuleCylinder(c.p0, c.p1, c.radius, c.pose, c.cylinder_radius, c.length), 5e-4)
        << "case " << k;
    EXPECT_NEAR((d.on_capsule - d.on_object).norm(), std::abs(d.distance), 1e-9) << "case " << k;
  }
  EXPECT_GT(apart, 300);
  EXPECT_GT(overlapping, 10);
}

TEST(CapsuleDistance, AnAxisInTheCylinderGetsTheSmallestTranslationThatFreesIt) {
  std::mt19937 rng(17);
  std::normal_distribution<double> gauss;
  int inside = 0;
  for (int k = 0; k < 400; ++k) {
    const CylinderCase c = randomCylinderCase(rng, 0.12);
    const ShapeDistance d = cylinderDistance(c);
    const double axis_depth = -(d.distance + c.radius);
    if (axis_depth <= 1e-3) continue;
    ++inside;
    const Eigen::Vector3d n = d.normal;
    // Moved along the normal by the depth, the axis just touches; a little less, it still meets.
    EXPECT_NEAR(cylinderDistance(c, (axis_depth + 1e-6) * n).distance + c.radius, 1e-6, 1e-7) << "case " << k;
    EXPECT_LT(cylinderDistance(c, (axis_depth - 1e-4) * n).distance + c.radius, 0.0) << "case " << k;
    // No other direction frees it sooner.
    for (int m = 0; m < 100; ++m) {
      const Eigen::Vector3d other = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      EXPECT_LT(cylinderDistance(c, (axis_depth - 1e-6) * other).distance + c.radius, 1e-9) << "case " << k;
    }
    // libccd's EPA agrees, to its tolerance.
    EXPECT_NEAR(d.distance, fclCapsuleCylinder(c.p0, c.p1, c.radius, c.pose, c.cylinder_radius, c.length), 2e-3)
        << "case " << k;
  }
  EXPECT_GT(inside, 100);
}

TEST(CapsuleDistance, CapsuleThroughAPostIsPushedOutSideways) {
  const Eigen::Isometry3d post = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.2));
  // Straight through the post's axis, 1 cm off it, and over its top cap.
  const ShapeDistance through =
      capsuleCylinderDistance(Eigen::Vector3d(0.3, 0, 0.2), Eigen::Vector3d(0.7, 0, 0.2), 0.04, post, 0.03, 0.3);
  EXPECT_NEAR(through.distance, -0.03 - 0.04, 1e-9);
  EXPECT_NEAR(std::abs(through.normal.y()), 1.0, 1e-9);
  const ShapeDistance off =
      capsuleCylinderDistance(Eigen::Vector3d(0.3, 0.01, 0.2), Eigen::Vector3d(0.7, 0.01, 0.2), 0.04, post, 0.03, 0.3);
  EXPECT_NEAR(off.distance, -0.02 - 0.04, 1e-9);
  EXPECT_NEAR((off.normal - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-9);
  const ShapeDistance over =
      capsuleCylinderDistance(Eigen::Vector3d(0.3, 0, 0.4), Eigen::Vector3d(0.7, 0, 0.4), 0.04, post, 0.03, 0.3);
  EXPECT_NEAR(over.distance, 0.05 - 0.04, 1e-12);
  EXPECT_NEAR((over.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-9);
}

TEST(CapsuleDistance, CapsuleCylinderNormalIsTheGradientOfTheDistanceUnderTranslation) {
  std::mt19937 rng(13);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const CylinderCase c = randomCylinderCase(rng, 0.3);
    const ShapeDistance d = cylinderDistance(c);
    if (std::abs(d.distance + c.radius) < 1e-3) continue;  // the axis on the surface: a kink
    ++checked;
    constexpr double h = 1e-6;
    Eigen::Vector3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      numeric[i] = (cylinderDistance(c, e).distance - cylinderDistance(c, -e).distance) / (2 * h);
    }
    EXPECT_LT((numeric - d.normal).norm(), 1e-4) << "case " << k << " distance " << d.distance;
  }
  EXPECT_GT(checked, 200);
}

TEST(CapsuleDistance, CapsuleSphereIsTheSegmentDistanceMinusBothRadii) {
  const ShapeDistance d = capsuleSphereDistance(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 0.1,
                                                Eigen::Vector3d(0.5, 0.5, 0), 0.2);
  EXPECT_NEAR(d.distance, 0.2, 1e-12);
  EXPECT_NEAR((d.normal - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.on_object - Eigen::Vector3d(0.5, 0.3, 0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace phri
