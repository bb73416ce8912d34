// CARMEN text logs (as in the Radish repository): FLASER, RLASER,
// ROBOTLASER1, ODOM and PARAM lines; other message types are counted and
// skipped.
//
// Corrected Radish logs (GMapping keyframes) carry the corrected pose in both
// pose fields of every FLASER, and after each scan an ODOM line stamped 0
// that restarts the odometry at that corrected pose; the ODOM lines that
// follow are raw dead reckoning from there. So the last ODOM before scan k+1,
// seen from the corrected pose of scan k, is the raw odometry increment
// k -> k+1 (../shared/data/README.md). Chaining those increments gives an
// odometry trajectory (`scan_odometry`, and one `odometry` sample per scan);
// the corrected poses become `reference_poses`.
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "io/log_parsers.hpp"
#include "io/text_file.hpp"

namespace tagalong::io {
namespace {

// Guard against absurd beam counts in a damaged line.
constexpr long kMaxBeams = 100000;

struct LaserLine {
  LaserScan scan;
  Pose2 pose, odom;  // "x y theta" and "odom_x odom_y odom_theta"
  std::size_t lineno = 0;
};

struct OdomLine {
  Pose2 pose;
  double v = 0, w = 0, stamp = 0;
};

class CarmenParser {
 public:
  CarmenParser(const std::string& name, const LogReadOptions& opt) : name_(name), opt_(opt) {}

  void line(std::size_t lineno, std::string_view text) {
    lineno_ = lineno;
    Tokens t(text);
    const std::string_view type = t.next();
    if (type.empty() || type[0] == '#') return;
    if (type == "FLASER" || type == "RLASER") {
      laser_old(t, std::string(type));
    } else if (type == "ROBOTLASER1" || type == "ROBOTLASER2") {
      robotlaser(t, std::string(type));
    } else if (type == "ODOM") {
      odom(t);
    } else if (type == "PARAM") {
      param(t);
    } else {
      ++skipped_[std::string(type.substr(0, 32))];
    }
  }

  Log finish();

 private:
  void set_range_max(Log& log) const;
  [[noreturn]] void bad(const std::string& type, const std::string& what) const {
    throw InputError(name_, "line " + std::to_string(lineno_) + " (" + type + ")", what);
  }

  template <typename T>
  T num(Tokens& t, const std::string& type, const char* field) {
    T v{};
    if (!t.number(v)) bad(type, std::string("missing or bad ") + field);
    return v;
  }

  Pose2 pose(Tokens& t, const std::string& type, const char* field) {
    const double x = num<double>(t, type, field), y = num<double>(t, type, field), th = num<double>(t, type, field);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th)) bad(type, std::string(field) + " is not finite");
    return {x, y, wrap_angle(th)};
  }

  double param_double(const std::string& key, double fallback) const {
    const auto it = params_.find(key);
    if (it == params_.end()) return fallback;
    try {
      std::size_t used = 0;
      const double v = std::stod(it->second, &used);
      return std::isfinite(v) ? v : fallback;
    } catch (...) {
      return fallback;
    }
  }

  // Beams of a laser without angle fields: spread over the field of view
  // (PARAM laser_front_laser_fov, else pi), centred on the sensor axis: an
  // odd count has a beam straight ahead (181 at 1 deg, 361 at 0.5 deg), an
  // even one straddles it (180 at 1 deg, 360 at 0.5 deg).
  void set_old_geometry(LaserScan& s, bool rear) const {
    double fov = param_double(rear ? "laser_rear_laser_fov" : "laser_front_laser_fov", M_PI);
    if (fov > 2 * M_PI + 1e-6) fov *= M_PI / 180.0;  // some logs give degrees
    if (!(fov > 0)) fov = M_PI;
    const std::size_t n = s.ranges_m.size();
    const double inc = n % 2 == 1 ? (n > 1 ? fov / double(n - 1) : 0.0) : fov / double(n);
    s.angle_increment_rad = float(inc);
    s.angle_min_rad = float(-inc * double(n - 1) / 2.0);
    s.range_min_m = 0.0f;
    s.range_max_m = 0.0f;  // set in finish() (see carmen_range_max_m)
    const double off = param_double(rear ? "robot_rearlaser_offset" : "robot_frontlaser_offset", 0.0);
    s.mount = rear ? Pose2(-off, 0, M_PI) : Pose2(off, 0, 0);
  }

  void read_ranges(Tokens& t, const std::string& type, long n, std::vector<float>& out) {
    if (n < 0 || n > kMaxBeams) bad(type, "beam count " + std::to_string(n) + " out of range");
    out.resize(std::size_t(n));
    for (long i = 0; i < n; ++i)
      if (!t.number(out[std::size_t(i)]))
        bad(type, "header says " + std::to_string(n) + " beams, line has only " + std::to_string(i) +
                      " readable ranges (wrong beam count?)");
  }

  bool wants(const std::string& type) {
    if (!opt_.scan_topic.empty()) return type == opt_.scan_topic;
    if (chosen_.empty()) chosen_ = type;  // the first laser type seen
    return type == chosen_;
  }

  void laser_old(Tokens& t, const std::string& type) {
    LaserLine l;
    l.lineno = lineno_;
    const long n = num<long>(t, type, "beam count");
    read_ranges(t, type, n, l.scan.ranges_m);
    l.pose = pose(t, type, "x y theta");
    l.odom = pose(t, type, "odom_x odom_y odom_theta");
    l.scan.stamp_s = num<double>(t, type, "timestamp");
    if (!std::isfinite(l.scan.stamp_s)) bad(type, "timestamp is not finite");
    if (!wants(type)) return;
    set_old_geometry(l.scan, type == "RLASER");
    lasers_.push_back(std::move(l));
    odom_since_scan_.push_back(false);
    last_odom_since_.emplace_back();
  }

  // ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy
  // remission_mode n r1..rn n_rem rem1..rem_m laser_x laser_y laser_th
  // robot_x robot_y robot_th tv rv fwd_safety side_safety turn_axis ts host ts
  void robotlaser(Tokens& t, const std::string& type) {
    LaserLine l;
    l.lineno = lineno_;
    num<double>(t, type, "laser_type");
    const double start = num<double>(t, type, "start_angle");
    const double fov = num<double>(t, type, "fov");
    const double res = num<double>(t, type, "angular_resolution");
    const double max_range = num<double>(t, type, "max_range");
    num<double>(t, type, "accuracy");
    num<double>(t, type, "remission_mode");
    const long n = num<long>(t, type, "beam count");
    read_ranges(t, type, n, l.scan.ranges_m);
    const long nrem = num<long>(t, type, "remission count");
    std::vector<float> rem;
    read_ranges(t, type, nrem, rem);
    const Pose2 laser = pose(t, type, "laser pose");
    l.pose = pose(t, type, "robot pose");
    l.odom = l.pose;
    for (const char* f : {"tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis"}) num<double>(t, type, f);
    l.scan.stamp_s = num<double>(t, type, "timestamp");
    if (!std::isfinite(start) || !std::isfinite(res) || !std::isfinite(max_range) || !std::isfinite(l.scan.stamp_s))
      bad(type, "non-finite angle, range or stamp field");
    (void)fov;
    if (!wants(type)) return;
    l.scan.angle_min_rad = float(start);
    l.scan.angle_increment_rad = float(res);
    l.scan.range_min_m = 0.0f;
    l.scan.range_max_m = float(max_range > 0 ? max_range : 0.0);
    l.scan.mount = l.pose.between(laser);  // laser in the base frame
    lasers_.push_back(std::move(l));
    odom_since_scan_.push_back(false);
    last_odom_since_.emplace_back();
  }

  void odom(Tokens& t) {
    OdomLine o;
    o.pose = pose(t, "ODOM", "x y theta");
    o.v = num<double>(t, "ODOM", "tv");
    o.w = num<double>(t, "ODOM", "rv");
    num<double>(t, "ODOM", "accel");
    o.stamp = num<double>(t, "ODOM", "timestamp");
    if (!std::isfinite(o.stamp) || !std::isfinite(o.v) || !std::isfinite(o.w)) bad("ODOM", "non-finite field");
    odoms_.push_back(o);
    if (!lasers_.empty()) {
      odom_since_scan_.back() = true;
      last_odom_since_.back() = o.pose;
    }
  }

  void param(Tokens& t) {
    const std::string_view key = t.next(), value = t.next();
    if (key.empty()) bad("PARAM", "missing name");
    params_[std::string(key)] = std::string(value);
  }

  std::string name_;
  LogReadOptions opt_;
  std::size_t lineno_ = 0;
  std::string chosen_;
  std::vector<LaserLine> lasers_;
  std::vector<OdomLine> odoms_;
  // Per scan: whether an ODOM came between it and the next scan, and the last one.
  std::vector<bool> odom_since_scan_;
  std::vector<Pose2> last_odom_since_;
  std::map<std::string, std::string> params_;
  std::map<std::string, std::size_t> skipped_;
};

// See LogReadOptions::carmen_range_max_m.
void CarmenParser::set_range_max(Log& log) const {
  float limit = float(opt_.carmen_range_max_m);
  std::string why = "given";
  if (!(limit > 0)) {
    float top = 0;
    std::size_t total = 0;
    for (const auto& s : log.scans)
      if (s.range_max_m == 0.0f)
        for (float r : s.ranges_m)
          if (std::isfinite(r)) top = std::max(top, r), ++total;
    std::size_t near_top = 0, below = 0;
    for (const auto& s : log.scans)
      if (s.range_max_m == 0.0f)
        for (float r : s.ranges_m) {
          if (!std::isfinite(r)) continue;
          near_top += r >= 0.99f * top ? 1 : 0;
          below += r >= 0.97f * top && r < 0.99f * top ? 1 : 0;
        }
    // A cluster: at least 0.1 % of the beams, and denser than the 2 % band
    // below it holds per unit of range by a factor of 4 (a spread of real
    // readings runs up to the top without one).
    // Only from 8 m up: the SICK codes are 8.19, 50 or 81.91 m, and a short
    // made log's repeated largest reading is not one.
    if (total > 0 && top >= 8.0f && double(near_top) >= 0.001 * double(total) && near_top > 2 * below) {
      limit = 0.99f * top;
      why = "no-return cluster: " + std::to_string(near_top) + " beams within 1 % of the largest reading " +
            std::to_string(top) + " m";
    } else {
      limit = std::nextafter(std::max(top, 1.0f), 1e30f);
      why = "just above the largest reading";
    }
  }
  bool used = false;
  for (auto& s : log.scans)
    if (s.range_max_m == 0.0f) s.range_max_m = limit, used = true;
  if (used) {
    log.info.attributes["carmen_range_max_m"] = std::to_string(limit);
    log.info.attributes["carmen_range_max_reason"] = why;
  }
}

bool same_pose(const Pose2& a, const Pose2& b) {
  return std::abs(a.x_m - b.x_m) < 1e-9 && std::abs(a.y_m - b.y_m) < 1e-9 &&
         std::abs(wrap_angle(a.theta_rad - b.theta_rad)) < 1e-9;
}

Log CarmenParser::finish() {
  Log log;
  log.info.format = "carmen";
  log.info.source_path = name_;
  for (const auto& [k, v] : params_) log.info.attributes["param." + k] = v;
  for (const auto& [k, n] : skipped_) log.info.attributes["skipped." + k] = std::to_string(n);
  if (!chosen_.empty() || !opt_.scan_topic.empty())
    log.info.attributes["laser"] = opt_.scan_topic.empty() ? chosen_ : opt_.scan_topic;
  std::size_t n = lasers_.size();
  if (opt_.max_scans > 0) n = std::min(n, opt_.max_scans);

  bool corrected = n > 0 && !odoms_.empty();
  for (std::size_t k = 0; k < n && corrected; ++k) corrected = same_pose(lasers_[k].pose, lasers_[k].odom);
  log.info.attributes["carmen_odometry"] = corrected ? "recovered from ODOM increments (corrected log)"
                                                     : "laser odometry fields (raw log)";
  log.scans.reserve(n);
  for (std::size_t k = 0; k < n; ++k) log.scans.push_back(std::move(lasers_[k].scan));
  set_range_max(log);
  if (corrected) {
    std::size_t missing = 0;
    log.reference_poses.reserve(n);
    for (std::size_t k = 0; k < n; ++k) log.reference_poses.push_back(lasers_[k].pose);
    log.scan_odometry.push_back(log.reference_poses[0]);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      Pose2 inc;  // no ODOM between the scans: odometry saw no motion
      if (odom_since_scan_[k]) inc = log.reference_poses[k].between(last_odom_since_[k]);
      else ++missing;
      log.scan_odometry.push_back(log.scan_odometry.back() * inc);
    }
    if (missing > 0)
      log.info.warnings.push_back(std::to_string(missing) +
                                  " scan pairs without an ODOM line between them: zero odometry increment assumed");
    for (std::size_t k = 0; k < n; ++k) {
      OdometrySample o;
      o.stamp_s = log.scans[k].stamp_s;
      o.pose = log.scan_odometry[k];
      log.odometry.push_back(o);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) log.scan_odometry.push_back(lasers_[k].odom);
    for (const auto& o : odoms_) {
      OdometrySample s;
      s.stamp_s = o.stamp;
      s.pose = o.pose;
      s.v_mps = o.v;
      s.w_radps = o.w;
      log.odometry.push_back(s);
    }
    std::size_t back = 0;
    for (std::size_t i = 1; i < log.odometry.size(); ++i) back += log.odometry[i].stamp_s < log.odometry[i - 1].stamp_s;
    if (back > 0) {
      // interpolate_odometry needs stamp order; keep the file's samples but sorted.
      std::stable_sort(log.odometry.begin(), log.odometry.end(),
                       [](const OdometrySample& a, const OdometrySample& b) { return a.stamp_s < b.stamp_s; });
      log.info.warnings.push_back(std::to_string(back) + " ODOM lines out of stamp order (sorted)");
    }
  }
  return log;
}

}  // namespace

Log parse_carmen(const std::string& name, std::string_view text, const LogReadOptions& opt) {
  CarmenParser p(name, opt);
  for_each_line(text, [&](std::size_t lineno, std::string_view line) { p.line(lineno, line); });
  Log log = p.finish();
  finish_log(log);
  return log;
}

Log read_text_log(const std::string& path, const LogReadOptions& opt, TextLogParser parse) {
  const TextFile f = read_text_file(path);
  Log log = parse(path, f.text, opt);
  if (f.truncated) log.info.warnings.push_back("truncated gzip stream: read up to the last complete line");
  return log;
}

Log read_carmen(const std::string& path, const LogReadOptions& opt) { return read_text_log(path, opt, parse_carmen); }

}  // namespace tagalong::io
