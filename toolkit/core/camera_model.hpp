#pragma once
// Pinhole camera and its mounting on the robot. Camera frame follows OpenCV:
// z forward along the optical axis, x right, y down. The robot base frame is
// x forward, y left, z up, origin on the floor below the base centre.
#include <optional>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tagalong {

struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 457.0;  // 640 px over a ~70 deg horizontal view
  double fy_px = 457.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
};

struct CameraMount {
  // Position of the optical centre in the base frame; the paper's camera is
  // 800 mm above the floor.
  double x_m = 0.0, y_m = 0.0, z_m = 0.8;
  // Yaw about base z (left positive), pitch down positive, roll about the axis.
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
};

class CameraModel {
 public:
  CameraModel() { update(); }
  CameraModel(CameraIntrinsics k, CameraMount m) : k_(k), m_(m) { update(); }

  const CameraIntrinsics& intrinsics() const { return k_; }
  const CameraMount& mount() const { return m_; }
  // Horizontal field of view from fx and the width.
  double horizontal_fov_rad() const;
  static CameraIntrinsics from_fov(int width_px, int height_px, double hfov_rad);

  // Base-frame point -> camera-frame point.
  Eigen::Vector3d base_to_camera(const Eigen::Vector3d& p_base) const;
  Eigen::Vector3d camera_to_base(const Eigen::Vector3d& p_cam) const;
  // Projection of a base-frame point; empty when it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_base) const;
  // The base-frame point at pixel (u, v) on the horizontal plane z = plane_z_m;
  // empty when the ray does not meet the plane in front of the camera.
  std::optional<Eigen::Vector3d> backproject_to_plane(const Eigen::Vector2d& uv,
                                                      double plane_z_m) const;

 private:
  void update();
  CameraIntrinsics k_;
  CameraMount m_;
  Eigen::Matrix3d R_base_cam_;  // columns: camera axes in base frame
  Eigen::Vector3d t_base_cam_;
};

}  // namespace tagalong
