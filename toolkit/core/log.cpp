#include "core/log.hpp"

#include <algorithm>

namespace tagalong {

std::optional<Pose2> interpolate_odometry(const std::vector<OdometrySample>& odom, double stamp_s) {
  if (odom.empty()) return std::nullopt;
  if (stamp_s <= odom.front().stamp_s) return odom.front().pose;
  if (stamp_s >= odom.back().stamp_s) return odom.back().pose;
  const auto it = std::upper_bound(odom.begin(), odom.end(), stamp_s,
                                   [](double t, const OdometrySample& s) { return t < s.stamp_s; });
  const OdometrySample& b = *it;
  const OdometrySample& a = *(it - 1);
  const double span = b.stamp_s - a.stamp_s;
  const double u = span > 0 ? (stamp_s - a.stamp_s) / span : 0.0;
  return Pose2(a.pose.x_m + u * (b.pose.x_m - a.pose.x_m), a.pose.y_m + u * (b.pose.y_m - a.pose.y_m),
               wrap_angle(a.pose.theta_rad + u * wrap_angle(b.pose.theta_rad - a.pose.theta_rad)));
}

long latest_at_or_before(const std::vector<double>& stamps_s, double stamp_s) {
  const auto it = std::upper_bound(stamps_s.begin(), stamps_s.end(), stamp_s);
  return long(it - stamps_s.begin()) - 1;
}

std::size_t count_non_monotonic(const std::vector<LaserScan>& scans) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < scans.size(); ++i) n += scans[i].stamp_s < scans[i - 1].stamp_s ? 1 : 0;
  return n;
}

namespace {

class MemoryLogSource : public LogSource {
 public:
  explicit MemoryLogSource(Log log) : log_(std::move(log)) {
    for (const auto& f : log_.frames) frame_stamps_.push_back(f.stamp_s);
    for (const auto& l : log_.legs) leg_stamps_.push_back(l.stamp_s);
  }
  const LogInfo& info() const override { return log_.info; }
  std::optional<CameraModel> camera() const override { return log_.camera; }
  std::size_t size() const override { return log_.scans.size(); }
  bool next(LogFrame& out) override {
    if (k_ >= log_.scans.size()) return false;
    out = LogFrame{};
    out.index = k_;
    out.scan = log_.scans[k_];
    const double t = out.scan.stamp_s;
    if (k_ < log_.scan_odometry.size()) out.odometry = log_.scan_odometry[k_];
    else out.odometry = interpolate_odometry(log_.odometry, t);
    if (k_ < log_.reference_poses.size()) out.reference = log_.reference_poses[k_];
    const long fi = latest_at_or_before(frame_stamps_, t);
    if (fi >= 0) out.image = log_.frames[std::size_t(fi)];
    if (k_ < log_.truth.size()) out.truth = log_.truth[k_];
    const long li = latest_at_or_before(leg_stamps_, t);
    if (li >= 0 && leg_stamps_[std::size_t(li)] == t) out.legs = log_.legs[std::size_t(li)];
    ++k_;
    return true;
  }

 private:
  Log log_;
  std::vector<double> frame_stamps_, leg_stamps_;
  std::size_t k_ = 0;
};

}  // namespace

std::unique_ptr<LogSource> make_log_source(Log log) { return std::make_unique<MemoryLogSource>(std::move(log)); }

}  // namespace tagalong
