#pragma once
// Rigid motion in the floor plane. Value type; angles in radians, lengths in m.
#include <cmath>
#include <Eigen/Core>

namespace tagalong {

inline double wrap_angle(double a_rad) {
  a_rad = std::fmod(a_rad + M_PI, 2.0 * M_PI);
  if (a_rad < 0) a_rad += 2.0 * M_PI;
  return a_rad - M_PI;
}

struct Pose2 {
  double x_m = 0, y_m = 0, theta_rad = 0;

  Pose2() = default;
  Pose2(double x, double y, double th) : x_m(x), y_m(y), theta_rad(th) {}

  // this * other: other expressed in this frame, mapped to the parent frame.
  Pose2 operator*(const Pose2& o) const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {x_m + c * o.x_m - s * o.y_m, y_m + s * o.x_m + c * o.y_m,
            wrap_angle(theta_rad + o.theta_rad)};
  }
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {x_m + c * p.x() - s * p.y(), y_m + s * p.x() + c * p.y()};
  }
  Pose2 inverse() const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {-c * x_m - s * y_m, s * x_m - c * y_m, wrap_angle(-theta_rad)};
  }
  // The motion that takes this pose to `to`, in this pose's frame.
  Pose2 between(const Pose2& to) const { return inverse() * to; }
  Eigen::Vector2d translation() const { return {x_m, y_m}; }
};

}  // namespace tagalong
