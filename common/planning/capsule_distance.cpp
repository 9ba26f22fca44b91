#include <phri/planning/capsule_distance.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace phri {
namespace {

/// min over t ∈ [0, 1] of the squared distance from a + t·d to the box [−h, h]; returns it and t.
double segmentToBoxSquared(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& h, double& t_best) {
  std::array<double, 8> breaks{};
  int count = 0;
  breaks[count++] = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    for (const double plane : {-h[k], h[k]}) {
      const double t = (plane - a[k]) / d[k];
      if (t > 0.0 && t < 1.0) breaks[count++] = t;
    }
  }
  breaks[count++] = 1.0;
  // At most 8 breaks: an insertion sort (std::sort's 16-element insertion pass draws a false
  // array-bounds warning from GCC 12 here).
  for (int i = 1; i < count; ++i) {
    for (int j = i; j > 0 && breaks[j - 1] > breaks[j]; --j) std::swap(breaks[j - 1], breaks[j]);
  }
  double best = std::numeric_limits<double>::infinity();
  t_best = 0.0;
  for (int piece = 0; piece + 1 < count; ++piece) {
    const double t0 = breaks[piece], t1 = breaks[piece + 1];
    const double mid = 0.5 * (t0 + t1);
    // On this piece each coordinate's excess over the box is affine: α + β·t, or zero.
    double aa = 0.0, ab = 0.0, bb = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = a[k] + mid * d[k];
      if (x > h[k] || x < -h[k]) {
        const double alpha = a[k] - (x > h[k] ? h[k] : -h[k]);
        aa += alpha * alpha, ab += alpha * d[k], bb += d[k] * d[k];
      }
    }
    const double t = bb > 0.0 ? std::clamp(-ab / bb, t0, t1) : t0;
    const double value = std::max(0.0, aa + 2.0 * ab * t + bb * t * t);
    if (value < best) best = value, t_best = t;
  }
  return best;
}

/// The capsule (axis point p, radius r) apart from a body whose nearest point to p is q, both
/// in the body's frame `pose`, with the axis outside the body (p ≠ q).
ShapeDistance axisOutside(const Eigen::Isometry3d& pose, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                          double axis_distance, double radius) {
  const Eigen::Vector3d n = (p - q) / axis_distance;
  ShapeDistance out;
  out.distance = axis_distance - radius;
  out.normal = pose.linear() * n;
  out.on_capsule = pose * Eigen::Vector3d(p - radius * n);
  out.on_object = pose * q;
  return out;
}

/// The capsule (axis a–b, radius r) whose axis meets a body, in the body's frame `pose`: moved
/// by `depth` along n (the smallest such translation) the axis just leaves it.
ShapeDistance axisInside(const Eigen::Isometry3d& pose, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& n, double depth, double radius) {
  const double s0 = n.dot(a), s1 = n.dot(b);
  const Eigen::Vector3d deepest = std::abs(s0 - s1) < 1e-12 ? Eigen::Vector3d(0.5 * (a + b)) : (s0 < s1 ? a : b);
  depth = std::max(0.0, depth);
  ShapeDistance out;
  out.distance = -depth - radius;
  out.normal = pose.linear() * n;
  out.on_capsule = pose * Eigen::Vector3d(deepest - radius * n);
  out.on_object = pose * Eigen::Vector3d(deepest + depth * n);
  return out;
}

}  // namespace

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d axis = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d p = v.cross(axis);
  return p.norm() > 1e-12 ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d::UnitZ();
}

ShapeDistance capsuleBoxDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                 const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
  const Eigen::Matrix3d& R = pose.linear();
  const Eigen::Vector3d a = R.transpose() * (p0 - pose.translation());
  const Eigen::Vector3d d = R.transpose() * (p1 - p0);
  double t = 0.0;
  const double squared = segmentToBoxSquared(a, d, half, t);
  constexpr double kTouch = 1e-20;  // (1e-10 m)²: the axis touches or enters the box
  if (squared > kTouch) {
    const Eigen::Vector3d p = a + t * d;
    return axisOutside(pose, p, p.cwiseMax(-half).cwiseMin(half), std::sqrt(squared), radius);
  }
  // The axis meets the box: the smallest translation that separates it, over the zonotope's
  // facet normals (any other direction has a larger support, so extra candidates are harmless).
  std::array<Eigen::Vector3d, 6> directions;
  int count = 0;
  for (int k = 0; k < 3; ++k) directions[count++] = Eigen::Vector3d::Unit(k);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d c = Eigen::Vector3d::Unit(k).cross(d);
    if (c.norm() > 1e-9 * std::max(1.0, d.norm())) directions[count++] = c.normalized();
  }
  double depth = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n_best = Eigen::Vector3d::UnitZ();
  for (int i = 0; i < count; ++i) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * directions[i];
      const double support = half.dot(n.cwiseAbs()) - std::min(n.dot(a), n.dot(a + d));
      if (support < depth) depth = support, n_best = n;
    }
  }
  return axisInside(pose, a, a + d, n_best, depth, radius);
}

namespace {

/// The axis a + t·d (t ∈ [0, 1]) meets the cylinder {x² + y² ≤ R², |z| ≤ half}: the smallest
/// translation that frees it, and its direction `n_best` (the header gives the argument for
/// the candidates).
double cylinderDepth(const Eigen::Vector3d& a, const Eigen::Vector3d& d, double R, double half, Eigen::Vector3d& n_best) {
  const Eigen::Vector3d b = a + d;
  const auto push = [&](const Eigen::Vector3d& n) {
    return R * std::hypot(n.x(), n.y()) + half * std::abs(n.z()) - std::min(n.dot(a), n.dot(b));
  };
  double depth = std::numeric_limits<double>::infinity();
  n_best = Eigen::Vector3d::UnitZ();
  const auto consider = [&](const Eigen::Vector3d& n) {
    const double value = push(n);
    if (value < depth) depth = value, n_best = n;
  };
  consider(Eigen::Vector3d::UnitZ());
  consider(-Eigen::Vector3d::UnitZ());
  {
    // Horizontal: away from the cylinder's axis, from the axis's nearest point seen from above.
    const Eigen::Vector2d a2 = a.head<2>(), d2 = d.head<2>();
    const double t = d2.squaredNorm() > 1e-24 ? std::clamp(-a2.dot(d2) / d2.squaredNorm(), 0.0, 1.0) : 0.0;
    const Eigen::Vector2d c = a2 + t * d2;
    const Eigen::Vector2d away = c.norm() > 1e-12 ? Eigen::Vector2d(c.normalized())
                                 : d2.norm() > 1e-12 ? Eigen::Vector2d(Eigen::Vector2d(-d2.y(), d2.x()).normalized())
                                                     : Eigen::Vector2d::UnitX();
    consider(Eigen::Vector3d(away.x(), away.y(), 0.0));
    consider(Eigen::Vector3d(-away.x(), -away.y(), 0.0));
  }
  if (d.norm() > 1e-12) {
    // Perpendicular to the axis: 48 samples of the circle, then golden section around the best.
    const Eigen::Vector3d u = anyPerpendicular(d), v = d.normalized().cross(u);
    const auto direction = [&](double psi) { return Eigen::Vector3d(std::cos(psi) * u + std::sin(psi) * v); };
    constexpr int kSamples = 48;
    constexpr double kStep = 2.0 * M_PI / kSamples;
    int best = 0;
    double best_value = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kSamples; ++k) {
      const double value = push(direction(k * kStep));
      if (value < best_value) best_value = value, best = k;
    }
    constexpr double kGolden = 0.6180339887498949;
    double lo = (best - 1) * kStep, hi = (best + 1) * kStep;
    double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
    double f1 = push(direction(x1)), f2 = push(direction(x2));
    while (hi - lo > 1e-10) {
      if (f1 < f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - kGolden * (hi - lo), f1 = push(direction(x1));
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + kGolden * (hi - lo), f2 = push(direction(x2));
      }
    }
    consider(direction(0.5 * (lo + hi)));
    consider(direction(best * kStep));
  }
  return depth;
}

}  // namespace

ShapeDistance capsuleCylinderDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                      const Eigen::Isometry3d& pose, double cylinder_radius, double length) {
  const Eigen::Matrix3d& R = pose.linear();
  const Eigen::Vector3d a = R.transpose() * (p0 - pose.translation());
  const Eigen::Vector3d d = R.transpose() * (p1 - p0);
  const Eigen::Vector3d b = a + d;
  const double half = 0.5 * length;
  // The nearest cylinder point q to p = a + t·d and the slope n · d of the distance there;
  // false when p is in the cylinder (or on it).
  Eigen::Vector3d p, q;
  double distance = 0.0, slope = 0.0;
  const auto at = [&](double t) {
    p = a + t * d;
    const double r = std::hypot(p.x(), p.y());
    const double scale = r > cylinder_radius ? cylinder_radius / r : 1.0;
    q = Eigen::Vector3d(scale * p.x(), scale * p.y(), std::clamp(p.z(), -half, half));
    distance = (p - q).norm();
    if (distance <= 0.0) return false;
    slope = (p - q).dot(d) / distance;
    return true;
  };
  const auto apart = [&]() {
    if (!at(1.0)) return false;
    const bool rising_at_end = slope > 0.0;
    if (!at(0.0)) return false;
    if (slope < 0.0 && rising_at_end) {
      double lo = 0.0, hi = 1.0;
      while (hi - lo > 1e-12) {
        const double mid = 0.5 * (lo + hi);
        if (!at(mid)) return false;
        (slope > 0.0 ? hi : lo) = mid;
      }
      return at(0.5 * (lo + hi));
    }
    return slope < 0.0 ? at(1.0) : true;  // still falling at the end: the end is nearest
  };
  if (apart()) return axisOutside(pose, p, q, distance, radius);
  Eigen::Vector3d n_best;
  const double depth = cylinderDepth(a, d, cylinder_radius, half, n_best);
  return axisInside(pose, a, b, n_best, depth, radius);
}

ShapeDistance capsuleSphereDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius,
                                    const Eigen::Vector3d& centre, double sphere_radius) {
  const Eigen::Vector3d d = p1 - p0;
  const double length2 = d.squaredNorm();
  const double t = length2 > 1e-14 ? std::clamp((centre - p0).dot(d) / length2, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d p = p0 + t * d;
  const Eigen::Vector3d gap = p - centre;
  const double centre_distance = gap.norm();
  ShapeDistance out;
  out.normal = centre_distance > 1e-12 ? Eigen::Vector3d(gap / centre_distance) : anyPerpendicular(d);
  out.distance = centre_distance - radius - sphere_radius;
  out.on_capsule = p - radius * out.normal;
  out.on_object = centre + sphere_radius * out.normal;
  return out;
}

}  // namespace phri
