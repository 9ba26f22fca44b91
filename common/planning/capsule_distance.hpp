#pragma once
/// @file
/// Signed distances of a capsule to a box, a sphere and a cylinder, for the planner's
/// robot–scene pairs: exact, and far cheaper than FCL's GJK/EPA (libccd), which took 60 % of a
/// plan's time (perf, 2026-12-14) and, for a capsule inside a post, up to 100 ms a call
/// (2026-12-24).
///
/// Capsule–box, separated: the squared distance from the capsule's axis p(t) to the box is
/// convex and piecewise quadratic in t, with pieces bounded where p(t) crosses a face plane;
/// each piece is minimised in closed form (cf. Ericson, "Real-Time Collision Detection", 2005,
/// 5.1.3 and 5.9). Penetrating: the depth is the distance from the origin to the boundary of
/// the Minkowski difference box ⊖ segment, a zonotope whose facet normals are the box's axes
/// and the cross products of the axes with the segment (van den Bergen, "Collision Detection
/// in Interactive 3D Environments", 2003, ch. 4): the smallest support over those directions.

#include <Eigen/Geometry>

namespace phri {

/// Signed distance (negative in penetration), a witness point on each body and the unit normal
/// along which the capsule moves away from the object (∂distance/∂(capsule translation)).
struct ShapeDistance {
  double distance = 0.0;
  Eigen::Vector3d on_capsule = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_object = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// Capsule with axis p0–p1 and radius r against the box `pose` · [−half, half], world frame.
ShapeDistance capsuleBoxDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                 const Eigen::Isometry3d& pose, const Eigen::Vector3d& half);

/// Capsule with axis p0–p1 and radius r against the solid cylinder `pose` · {x² + y² ≤ R²,
/// |z| ≤ length/2}.
///
/// Axis outside: the distance from a point to a convex body is convex and, outside the body,
/// differentiable with derivative n · d along the axis p0 + t·d (n the unit vector from the
/// nearest body point); the nearest axis point is where it changes sign, found by bisection to
/// 1e-12 in t.
///
/// Axis inside: the depth is min over unit n of g(n) = R·|n_xy| + h·|n_z| − min(n·p0, n·p1)
/// (cylinder frame, h = length/2), the support function of the Minkowski difference
/// cylinder ⊖ axis (as for the box). Inside each region where g is smooth, g = R·|n_xy| + w·n
/// for a fixed w, whose only minimum on the sphere is negative, which g cannot be when the axis
/// meets the cylinder. So the minimum lies where g is not smooth: n = ±z, n horizontal (closed
/// form: R less the axis's distance from the cylinder's axis, seen from above), or n ⊥ p1 − p0
/// (a circle of directions: sampled, then refined by golden section).
ShapeDistance capsuleCylinderDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                      const Eigen::Isometry3d& pose, double cylinder_radius, double length);

/// Any unit vector perpendicular to `v` (v need not be unit; UnitZ when v is zero).
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v);

/// Capsule with axis p0–p1 and radius r against a sphere.
ShapeDistance capsuleSphereDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                    const Eigen::Vector3d& centre, double sphere_radius);

}  // namespace phri
