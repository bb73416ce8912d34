#include "experiments/mapping/worst_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mapping/pcl_icp.hpp"
#include "mapping/plicp.hpp"
#include "mapping/scan_points.hpp"
#include "mapping/scan_score.hpp"

namespace tagalong::eval {
namespace {

struct PairError {
  std::size_t k = 0;
  double t_m = 0, r_deg = 0;
  double score() const { return std::max(t_m / 0.2, r_deg / 5.0); }
};

PairError error_of(const std::vector<Pose2>& est, const std::vector<Pose2>& ref, std::size_t k, std::size_t from) {
  const Pose2 e = ref[from].between(ref[k]).inverse() * est[from].between(est[k]);
  return {k, e.translation().norm(), std::abs(e.theta_rad) * 180.0 / M_PI};
}
PairError error_of(const std::vector<Pose2>& est, const std::vector<Pose2>& ref, std::size_t k) {
  return error_of(est, ref, k, k - 1);
}
bool gross(const PairError& e) { return e.t_m > 0.2 || e.r_deg > 5.0; }

// Reference scan grey, current scan at the reference motion green, at the
// odometry seed blue, at the estimate red; 100 px per metre around the robot.
void draw_pair(const Log& log, std::size_t k, const Pose2& ref_motion, const Pose2& odo_motion,
               const Pose2& est_motion, const std::string& path) {
  const int size = 1000;
  const double px_per_m = 50.0;
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  auto draw = [&](const LaserScan& s, const Pose2& base, const cv::Scalar& col) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s.is_valid(i) || (s.range_max_m > 0 && s.ranges_m[i] >= s.range_max_m)) continue;
      const Eigen::Vector2d p = base * (s.mount * s.point(i));
      const cv::Point q(int(size / 2 + p.x() * px_per_m), int(size / 2 - p.y() * px_per_m));
      cv::circle(img, q, 2, col, cv::FILLED);
    }
  };
  draw(log.scans[k - 1], Pose2(), cv::Scalar(120, 120, 120));
  draw(log.scans[k], odo_motion, cv::Scalar(255, 80, 0));
  draw(log.scans[k], ref_motion, cv::Scalar(0, 170, 0));
  draw(log.scans[k], est_motion, cv::Scalar(0, 0, 230));
  cv::circle(img, cv::Point(size / 2, size / 2), 4, cv::Scalar(0, 0, 0), cv::FILLED);
  cv::imwrite(path, img);
}

}  // namespace

void report_worst_pairs(const Log& log, const std::string& log_name, const MethodEval& method,
                        const MethodEval& odometry, std::size_t count, const std::string& dump_dir, std::ostream& out,
                        const mapping::MappingOptions& opt) {
  const auto& ref = log.reference_poses;
  const std::size_t n = std::min({method.poses.size(), ref.size(), odometry.poses.size()});
  std::vector<PairError> errs;
  for (std::size_t k = 1; k < n; ++k) errs.push_back(error_of(method.poses, ref, k));
  std::sort(errs.begin(), errs.end(), [](const PairError& a, const PairError& b) { return a.score() > b.score(); });
  if (errs.size() > count) errs.resize(count);
  if (!dump_dir.empty()) std::filesystem::create_directories(dump_dir);
  char line[512];
  out << "worst " << errs.size() << " pairs of " << method.name << " on " << log_name
      << " (k: error m/deg, odometry error m/deg, reference step m/deg, matcher report; 'from ref': where our ICP"
         " seeded at the reference motion itself ends, m/deg from it - far means the scans' best local fit disagrees"
         " with the reference)\n";
  for (const auto& e : errs) {
    const PairError o = error_of(odometry.poses, ref, e.k);
    const Pose2 rm = ref[e.k - 1].between(ref[e.k]);
    std::snprintf(line, sizeof line, "  %6zu: %.3f / %6.2f | odo %.3f / %6.2f | step %.2f / %6.1f", e.k, e.t_m,
                  e.r_deg, o.t_m, o.r_deg, rm.translation().norm(), rm.theta_rad * 180.0 / M_PI);
    out << line;
    if (e.k < method.reports.size()) {
      const auto& r = method.reports[e.k];
      std::snprintf(line, sizeof line, " | %s inl %.2f res %.3f hyp %d it %d%s %s", r.matched ? "used" : "ODOM",
                    r.inlier_fraction, r.residual_m, r.hypotheses, r.iterations, r.degenerate ? " DEGEN" : "",
                    r.failure.c_str());
      out << line;
    }
    {
      mapping::PlIcpOptions o = opt.icp;
      o.hypothesis_rot_count = 0;
      const auto r = mapping::match_plicp(mapping::prepare_scan(log.scans[e.k - 1], opt.points),
                                          mapping::prepare_scan(log.scans[e.k], opt.points), rm, o);
      const Pose2 d = rm.inverse() * r.motion;
      std::snprintf(line, sizeof line, " | from ref %.3f / %.2f%s", d.translation().norm(),
                    std::abs(d.theta_rad) * 180.0 / M_PI, r.ok ? "" : " (failed)");
      out << line;
    }
    // Whose error is it? If the reference's pose k alone is off, both of our
    // independent matches k-1 -> k and k -> k+1 miss it by opposite amounts
    // and our two-step motion k-1 -> k+1 agrees with the reference's; PCL's
    // ICP (an independent matcher) then also disagrees with the reference.
    if (e.k + 1 < n) {
      const PairError two = error_of(method.poses, ref, e.k + 1, e.k - 1);
      const PairError next = error_of(method.poses, ref, e.k + 1);
      const mapping::ScanPoints a = mapping::prepare_scan(log.scans[e.k - 1], opt.points);
      const mapping::ScanPoints b = mapping::prepare_scan(log.scans[e.k], opt.points);
      std::string pcl = "-";
      if (opt.pcl_icp.available()) {
        const auto pr = mapping::match_pcl_icp(a, b, odometry.poses[e.k - 1].between(odometry.poses[e.k]), opt.pcl_icp);
        const Pose2 dp = rm.inverse() * pr.motion;
        const Pose2 du = method.poses[e.k - 1].between(method.poses[e.k]).inverse() * pr.motion;
        std::snprintf(line, sizeof line, "%.3f / %.2f (from ours %.3f / %.2f)%s", dp.translation().norm(),
                      std::abs(dp.theta_rad) * 180.0 / M_PI, du.translation().norm(),
                      std::abs(du.theta_rad) * 180.0 / M_PI, pr.ok ? "" : " failed");
        pcl = line;
      }
      {
        const mapping::ScanScoreField f(a, {});
        const Pose2 om = odometry.poses[e.k - 1].between(odometry.poses[e.k]);
        const Pose2 um = method.poses[e.k - 1].between(method.poses[e.k]);
        std::snprintf(line, sizeof line, " | score ref %.3f ours %.3f odo %.3f", f.score(b, rm), f.score(b, um),
                      f.score(b, om));
        out << line;
      }
      const bool ref_suspect = gross(e) && gross(next) && !gross(two);
      std::snprintf(line, sizeof line, " | next %.3f / %.2f, two-step %.3f / %.2f | pcl %s%s", next.t_m, next.r_deg,
                    two.t_m, two.r_deg, pcl.c_str(), ref_suspect ? " | REFERENCE POSE SUSPECT" : "");
      out << line;
    }
    out << "\n";
    if (!dump_dir.empty())
      draw_pair(log, e.k, rm, odometry.poses[e.k - 1].between(odometry.poses[e.k]),
                method.poses[e.k - 1].between(method.poses[e.k]),
                (std::filesystem::path(dump_dir) / (log_name + "_pair" + std::to_string(e.k) + ".png")).string());
  }
}

}  // namespace tagalong::eval
