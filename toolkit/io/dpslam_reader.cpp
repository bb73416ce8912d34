// Duke DP-SLAM text logs: "Odometry x y theta" then "Laser n r0 .. r(n-1)"
// (metres, -90..+90 deg at 1 deg for 181), one pair per scan, no stamps.
#include <cmath>

#include "core/error.hpp"
#include "io/log_parsers.hpp"
#include "io/text_file.hpp"

namespace tagalong::io {

Log parse_dpslam(const std::string& name, std::string_view text, const LogReadOptions& opt) {
  Log log;
  log.info.format = "dpslam";
  log.info.source_path = name;
  log.info.attributes["stamps"] = "none in the file: scan k is stamped k * " + std::to_string(opt.dpslam_period_s) + " s";
  std::optional<Pose2> odom;
  std::size_t unpaired = 0;
  for_each_line(text, [&](std::size_t lineno, std::string_view line) {
    if (opt.max_scans > 0 && log.scans.size() >= opt.max_scans) return;
    Tokens t(line);
    const std::string_view type = t.next();
    if (type.empty()) return;
    auto bad = [&](const std::string& what) {
      throw InputError(name, "line " + std::to_string(lineno) + " (" + std::string(type.substr(0, 32)) + ")", what);
    };
    if (type == "Odometry" || type == "ODOMETRY") {
      double x, y, th;
      if (!t.number(x) || !t.number(y) || !t.number(th)) bad("expected 'Odometry x y theta'");
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th)) bad("pose is not finite");
      if (odom) ++unpaired;
      odom = Pose2(x, y, wrap_angle(th));
    } else if (type == "Laser" || type == "LASER") {
      long n = 0;
      if (!t.number(n) || n <= 0 || n > 100000) bad("missing or bad beam count");
      LaserScan s;
      s.ranges_m.resize(std::size_t(n));
      for (long i = 0; i < n; ++i)
        if (!t.number(s.ranges_m[std::size_t(i)]))
          bad("header says " + std::to_string(n) + " beams, line has only " + std::to_string(i) +
              " readable ranges (wrong beam count?)");
      if (!odom) bad("laser reading without an Odometry line before it");
      s.stamp_s = double(log.scans.size()) * opt.dpslam_period_s;
      s.angle_increment_rad = float(n > 1 ? M_PI / double(n - 1) : 0.0);
      s.angle_min_rad = float(-M_PI / 2);
      s.range_min_m = 0.0f;
      s.range_max_m = float(opt.dpslam_range_max_m);
      OdometrySample o;
      o.stamp_s = s.stamp_s;
      o.pose = *odom;
      log.odometry.push_back(o);
      log.scan_odometry.push_back(*odom);
      log.scans.push_back(std::move(s));
      odom.reset();
    } else {
      bad("unknown line type (expected Odometry or Laser)");
    }
  });
  if (unpaired > 0)
    log.info.warnings.push_back(std::to_string(unpaired) + " Odometry lines without a Laser line (skipped)");
  finish_log(log);
  return log;
}

Log read_dpslam(const std::string& path, const LogReadOptions& opt) { return read_text_log(path, opt, parse_dpslam); }

}  // namespace tagalong::io
