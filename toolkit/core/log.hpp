#pragma once
// The in-memory log every reader fills and every tool consumes. A log may be
// held whole (Log) or walked frame by frame (LogSource, for large files).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.hpp"
#include "core/laser_scan.hpp"
#include "core/pose2.hpp"

namespace tagalong {

struct OdometrySample {
  double stamp_s = 0;
  Pose2 pose;  // dead-reckoned base pose in the odometry frame
  double v_mps = 0, w_radps = 0;
};

// One encoded camera image (JPEG/PNG bytes as the camera or bag gave them, or
// raw pixels); decode with vision/ or cv::imdecode.
struct CameraFrame {
  double stamp_s = 0;
  std::string encoding = "jpeg";  // "jpeg", "png", "bgr8", "mono8", "rgb8"
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> data;
};

struct PersonState {
  int id = -1;  // 0 = the target in simulated logs
  double x_m = 0, y_m = 0;  // robot base frame at the frame's stamp
  double vx_mps = 0, vy_mps = 0;
  // Image box of the person in the camera frame (x, y, w, h in px); w = 0 when
  // not visible.
  float box_x_px = 0, box_y_px = 0, box_w_px = 0, box_h_px = 0;
  float visible_fraction = 0;  // share of the figure not occluded, 0..1
};

// Ground truth for one scan, when known (simulated logs).
struct TruthFrame {
  double stamp_s = 0;
  Pose2 robot_world;  // true robot pose in the world frame
  std::optional<PersonState> target;
  std::vector<PersonState> others;
  // Per beam: -1 = static world / no return, otherwise the PersonState id hit.
  std::vector<std::int16_t> beam_owner;
  bool other_in_view = false;  // anything other than the target in the laser or camera view
};

// Labelled leg positions for one scan (sensor frame), as in the leg_tracker bags.
struct LegLabels {
  double stamp_s = 0;
  std::vector<Eigen::Vector2d> legs_m;
};

struct LogInfo {
  std::string format;       // "hdf5", "carmen", "dpslam", "rosbag", "sim"
  std::string source_path;  // where it was read from
  std::string name;         // a short name, e.g. "intel-corrected"
  std::size_t non_monotonic_stamps = 0;
  std::size_t invalid_beams = 0;
  std::vector<std::string> warnings;
  std::map<std::string, std::string> attributes;  // free-form provenance
};

struct Log {
  LogInfo info;
  std::vector<LaserScan> scans;
  std::vector<OdometrySample> odometry;  // raw dead reckoning
  // Per scan, when the source has it: a reference pose (the corrected Radish
  // poses) and the odometry pose aligned to the scan.
  std::vector<Pose2> reference_poses;
  std::vector<Pose2> scan_odometry;
  std::vector<CameraFrame> frames;
  std::optional<CameraModel> camera;
  std::vector<TruthFrame> truth;  // empty, or one per scan
  std::vector<LegLabels> legs;    // empty, or one per labelled scan
};

// Frame-by-frame view: one scan with whatever goes with it.
struct LogFrame {
  std::size_t index = 0;
  LaserScan scan;
  std::optional<Pose2> odometry;   // odometry pose at the scan
  std::optional<Pose2> reference;  // reference pose at the scan
  std::optional<CameraFrame> image;  // the latest image at or before the scan
  std::optional<TruthFrame> truth;
  std::optional<LegLabels> legs;  // the labels stamped at this scan, when labelled
};

class LogSource {
 public:
  virtual ~LogSource() = default;
  virtual const LogInfo& info() const = 0;
  virtual std::optional<CameraModel> camera() const = 0;
  virtual std::size_t size() const = 0;  // number of scans
  // Fills `out` with the next frame; false at the end.
  virtual bool next(LogFrame& out) = 0;
};

// Odometry pose at `stamp_s`, linearly interpolated between the samples
// around it (angles through the shortest turn); the first or last sample when
// outside; empty when there are no samples. Samples must be in stamp order.
std::optional<Pose2> interpolate_odometry(const std::vector<OdometrySample>& odom, double stamp_s);

// Index of the latest frame stamped at or before `stamp_s` (frames in stamp
// order), or -1 when none is.
long latest_at_or_before(const std::vector<double>& stamps_s, double stamp_s);

// How many scans carry a stamp smaller than the scan before them.
std::size_t count_non_monotonic(const std::vector<LaserScan>& scans);

// Frame-by-frame view of a log held in memory (for the sources that have to
// parse a whole text file anyway, and for simulated logs).
std::unique_ptr<LogSource> make_log_source(Log log);

}  // namespace tagalong
