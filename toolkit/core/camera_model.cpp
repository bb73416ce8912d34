#include "core/camera_model.hpp"

#include <cmath>

namespace tagalong {

void CameraModel::update() {
  // Camera axes for zero yaw/pitch/roll: optical axis (z_cam) = base x,
  // x_cam = -base y (right), y_cam = -base z (down).
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d(0, -1, 0);
  R0.col(1) = Eigen::Vector3d(0, 0, -1);
  R0.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(m_.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Pitch down positive: rotation about base -y... about the camera's x axis in
  // its own frame, positive tilting the optical axis toward the floor.
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(-m_.pitch_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(m_.roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  R_base_cam_ = yaw * R0 * pitch * roll;
  t_base_cam_ = Eigen::Vector3d(m_.x_m, m_.y_m, m_.z_m);
}

double CameraModel::horizontal_fov_rad() const { return 2.0 * std::atan(0.5 * k_.width_px / k_.fx_px); }

CameraIntrinsics CameraModel::from_fov(int width_px, int height_px, double hfov_rad) {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = k.fy_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

Eigen::Vector3d CameraModel::base_to_camera(const Eigen::Vector3d& p) const {
  return R_base_cam_.transpose() * (p - t_base_cam_);
}

Eigen::Vector3d CameraModel::camera_to_base(const Eigen::Vector3d& p) const {
  return R_base_cam_ * p + t_base_cam_;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_base) const {
  const Eigen::Vector3d pc = base_to_camera(p_base);
  if (pc.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d(k_.fx_px * pc.x() / pc.z() + k_.cx_px, k_.fy_px * pc.y() / pc.z() + k_.cy_px);
}

std::optional<Eigen::Vector3d> CameraModel::backproject_to_plane(const Eigen::Vector2d& uv,
                                                                 double plane_z_m) const {
  const Eigen::Vector3d ray_cam((uv.x() - k_.cx_px) / k_.fx_px, (uv.y() - k_.cy_px) / k_.fy_px, 1.0);
  const Eigen::Vector3d ray = R_base_cam_ * ray_cam;
  if (std::abs(ray.z()) < 1e-12) return std::nullopt;
  const double t = (plane_z_m - t_base_cam_.z()) / ray.z();
  if (t <= 0) return std::nullopt;
  return t_base_cam_ + t * ray;
}

}  // namespace tagalong
