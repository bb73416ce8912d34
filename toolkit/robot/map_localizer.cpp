#include "robot/map_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Dense>

#include "mapping/scan_points.hpp"

namespace tagalong::robot {

MapLocalizer::MapLocalizer(const OccupancyGrid& map, const mapping::MappingOptions& opt, LocalizerOptions lo)
    : caster_(map), opt_(opt), lo_(lo) {}

void MapLocalizer::reset(const Pose2& pose, double sigma_m, double sigma_rad) {
  pose_ = pose;
  P_ = Eigen::Vector3d(sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad).asDiagonal();
}

LaserScan MapLocalizer::virtual_scan(const LaserScan& like, const Pose2& robot, std::vector<float>* known_m) const {
  LaserScan v = like;
  const Pose2 sensor = robot * like.mount;
  const OccupancyGrid& g = caster_.grid();
  if (known_m) known_m->assign(v.size(), float(like.range_max_m));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double a = sensor.theta_rad + like.angle_rad(i), dx = std::cos(a), dy = std::sin(a);
    const mapping::GridHit h = caster_.cast(sensor.x_m, sensor.y_m, dx, dy, std::min(double(like.range_max_m), lo_.max_range_m + 0.5));
    bool wall = h.hit && h.t_m < std::min(double(like.range_max_m), lo_.max_range_m + 0.5);
    if (wall) {
      // The caster stops at walls and at unknown cells; only a wall is a
      // surface the real laser can see.
      const Eigen::Vector2i c =
          g.cell_of({sensor.x_m + dx * (h.t_m + 0.25 * g.resolution_m), sensor.y_m + dy * (h.t_m + 0.25 * g.resolution_m)});
      wall = g.in_bounds(c.x(), c.y()) && g.at(c.x(), c.y()) == Cell::Occupied;
      if (!wall && known_m) (*known_m)[i] = float(h.t_m);
    }
    v.ranges_m[i] = float(wall ? h.t_m : like.range_max_m);
    v.valid[i] = wall ? 1 : 0;
  }
  return v;
}

mapping::PlIcpResult MapLocalizer::match(const LaserScan& scan, const Pose2& predicted) const {
  std::vector<float> known_m;
  const mapping::ScanPoints ref = mapping::prepare_scan(virtual_scan(scan, predicted, &known_m), opt_.points);
  // Real returns beyond what the outward way saw along their beam (behind
  // the start, say) have nothing in the map to match, and near the edge of
  // the known region they would pull the pose onto the wrong walls.
  LaserScan seen = scan;
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen.is_valid(i) && (seen.ranges_m[i] > known_m[i] + 0.1f || seen.ranges_m[i] > lo_.max_range_m))
      seen.valid[i] = 0;
  return mapping::match_plicp(ref, mapping::prepare_scan(seen, opt_.points), Pose2(), opt_.icp);
}

Localized MapLocalizer::step(const Pose2& inc, double dt, const LaserScan& scan) {
  // Predict: compose the increment; its error (along, across, turn) grows
  // with the distance and turn travelled, plus a heading drift per second.
  const double th = pose_.theta_rad, c = std::cos(th), s = std::sin(th);
  const Eigen::Vector2d d_map(c * inc.x_m - s * inc.y_m, s * inc.x_m + c * inc.y_m);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -d_map.y();
  F(1, 2) = d_map.x();
  const double step_m = std::hypot(inc.x_m, inc.y_m);
  const double sd = lo_.odometry_sigma_rel * step_m + 1e-4;
  const double st = lo_.odometry_sigma_rel * std::abs(inc.theta_rad) + lo_.heading_drift_radps * std::max(dt, 0.0);
  pose_ = pose_ * inc;
  P_ = F * P_ * F.transpose();
  // The errors are systematic as much as random (a wheel-radius error, a
  // constant heading drift), so they add to the standard deviation, not to
  // the variance: sigma grows linearly with distance and time, as drift does.
  const Eigen::Vector3d grow(sd, sd, st);
  for (int i = 0; i < 3; ++i) P_(i, i) += 2.0 * std::sqrt(std::max(P_(i, i), 0.0)) * grow(i) + grow(i) * grow(i);

  Localized out;
  out.match = match(scan, pose_);
  const Pose2& m = out.match.motion;
  if (out.match.ok && std::hypot(m.x_m, m.y_m) <= lo_.max_correction_m && std::abs(m.theta_rad) <= lo_.max_correction_rad) {
    // The match says where the base is relative to the prediction (robot
    // axes); in map axes that is z, with covariance G R G'.
    const double c1 = std::cos(pose_.theta_rad), s1 = std::sin(pose_.theta_rad);
    Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
    G.topLeftCorner<2, 2>() << c1, -s1, s1, c1;
    const Eigen::Vector3d z = G * Eigen::Vector3d(m.x_m, m.y_m, m.theta_rad);
    const Eigen::Matrix3d R = lo_.match_covariance_scale * G * out.match.covariance * G.transpose();
    const Eigen::Matrix3d S = P_ + R;
    const Eigen::Matrix3d S_inv = S.inverse();
    out.mahalanobis2 = z.dot(S_inv * z);
    if (std::isfinite(out.mahalanobis2) && out.mahalanobis2 <= lo_.gate_chi2) {
      const Eigen::Matrix3d K = P_ * S_inv;
      const Eigen::Vector3d dx = K * z;
      pose_ = Pose2(pose_.x_m + dx(0), pose_.y_m + dx(1), wrap_angle(pose_.theta_rad + dx(2)));
      P_ = (Eigen::Matrix3d::Identity() - K) * P_;
      P_ = 0.5 * (P_ + P_.transpose());
      out.corrected = true;
    }
  }
  out.pose = pose_;
  return out;
}

}  // namespace tagalong::robot
