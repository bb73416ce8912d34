#pragma once
// Small logs made in the tests, with every part of the in-memory log filled.
#include <cmath>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "core/log.hpp"

namespace tagalong::test {

inline LaserScan made_scan(std::size_t k, std::size_t beams) {
  LaserScan s;
  s.stamp_s = 100.0 + 0.1 * double(k);
  s.angle_min_rad = float(-M_PI / 2);
  s.angle_increment_rad = float(M_PI / double(beams - 1));
  s.range_min_m = 0.05f;
  s.range_max_m = 8.0f;
  s.mount = Pose2(0.1, 0.0, 0.0);
  for (std::size_t i = 0; i < beams; ++i) s.ranges_m.push_back(1.0f + 0.01f * float(i) + 0.001f * float(k));
  return s;
}

// n scans of `beams` beams at 10 Hz; odometry at 20 Hz moving 0.5 m/s along x;
// a JPEG frame every 3 scans; truth and legs on every scan; a few bad beams.
inline Log made_log(std::size_t n, std::size_t beams, bool with_images = true) {
  Log log;
  log.info.format = "sim";
  log.info.name = "made";
  log.info.source_path = "/nowhere/made";
  log.info.attributes["seed"] = "42";
  log.info.warnings = {"first warning", "second warning"};
  for (std::size_t k = 0; k < n; ++k) {
    LaserScan s = made_scan(k, beams);
    if (k == 1) {
      s.ranges_m[0] = std::numeric_limits<float>::quiet_NaN();
      s.ranges_m[1] = std::numeric_limits<float>::infinity();
      s.ranges_m[2] = -1.0f;
      s.ranges_m[3] = 9.0f;
    }
    log.info.invalid_beams += s.sanitize();
    log.scans.push_back(s);
    log.reference_poses.emplace_back(0.05 * double(k), 0.0, 0.01 * double(k));
    log.scan_odometry.emplace_back(0.05 * double(k) + 0.001, 0.002, 0.01 * double(k));
    TruthFrame t;
    t.stamp_s = s.stamp_s;
    t.robot_world = Pose2(double(k), 2.0, 0.1);
    PersonState target;
    target.id = 0;
    target.x_m = 1.5;
    target.y_m = 0.1 * double(k);
    target.box_w_px = 40;
    target.visible_fraction = 0.75f;
    t.target = target;
    if (k % 2 == 0) {
      PersonState o;
      o.id = 3;
      o.x_m = -2;
      t.others.push_back(o);
      t.other_in_view = true;
    }
    t.beam_owner.assign(beams, -1);
    t.beam_owner[k % beams] = 0;
    log.truth.push_back(t);
    LegLabels l;
    l.stamp_s = s.stamp_s;
    l.legs_m = {Eigen::Vector2d(1.0, 0.1 * double(k)), Eigen::Vector2d(1.2, 0.1 * double(k))};
    if (k % 4 == 0) log.legs.push_back(l);
  }
  for (std::size_t i = 0; i < 2 * n; ++i) {
    OdometrySample o;
    o.stamp_s = 100.0 + 0.05 * double(i);
    o.pose = Pose2(0.025 * double(i), 0, 0);
    o.v_mps = 0.5;
    log.odometry.push_back(o);
  }
  if (with_images) {
    log.camera = CameraModel(CameraModel::from_fov(64, 48, 1.2), CameraMount{0.1, 0, 0.8, 0, 0.05, 0});
    for (std::size_t k = 0; k < n; k += 3) {
      cv::Mat img(48, 64, CV_8UC3, cv::Scalar(double(k % 255), 100, 200));
      CameraFrame f;
      f.stamp_s = log.scans[k].stamp_s;
      f.width_px = 64;
      f.height_px = 48;
      cv::imencode(".jpg", img, f.data);
      log.frames.push_back(f);
    }
  }
  return log;
}

}  // namespace tagalong::test
