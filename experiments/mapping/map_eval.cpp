#include "experiments/mapping/map_eval.hpp"

#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "experiments/mapping/removal_check.hpp"
#include "mapping/pcl_icp.hpp"

namespace tagalong::eval {

namespace {
bool gross(const Pose2& e) {
  return e.translation().norm() > kGrossTransM || std::abs(e.theta_rad) > kGrossRotDeg * M_PI / 180.0;
}

void find_reference_suspects(const Log& log, const mapping::MappingOptions& opt, LogEval& out) {
  const MethodEval* icp = nullptr;
  const MethodEval* pcl = nullptr;
  for (const auto& m : out.methods) {
    if (m.name == "icp") icp = &m;
    if (m.name == "pcl_icp") pcl = &m;
  }
  if (!icp || !opt.pcl_icp.available()) return;
  const auto& ref = log.reference_poses;
  std::vector<std::uint8_t> skip(ref.size(), 0);
  mapping::TrajectoryWarnings w;
  std::vector<std::string> msgs;
  const std::vector<Pose2> odo = mapping::odometry_increments(log, opt, w, msgs);
  for (std::size_t k = 1; k < ref.size() && k < icp->poses.size(); ++k) {
    const Pose2 rm = ref[k - 1].between(ref[k]);
    const Pose2 um = icp->poses[k - 1].between(icp->poses[k]);
    if (!gross(rm.inverse() * um)) continue;
    const mapping::ScanPoints a = mapping::prepare_scan(log.scans[k - 1], opt.points);
    const mapping::ScanPoints b = mapping::prepare_scan(log.scans[k], opt.points);
    Pose2 pm;
    if (pcl) {
      pm = pcl->poses[k - 1].between(pcl->poses[k]);
    } else {
      const auto r = mapping::match_pcl_icp(a, b, odo[k], opt.pcl_icp);
      if (!r.ok) continue;
      pm = r.motion;
    }
    if (gross(um.inverse() * pm)) continue;
    const mapping::ScanScoreField f(a, opt.icp.score);
    if (f.score(b, um) < f.score(b, rm) + 0.1) continue;
    skip[k] = 1;
    out.reference_suspect.push_back(k);
    // The reference's pose k alone is off when our two-step motion k-1 ->
    // k+1 agrees with the reference's: then the next pair is its error too.
    if (k + 1 < ref.size() && k + 1 < icp->poses.size()) {
      const Pose2 two = ref[k - 1].between(ref[k + 1]).inverse() * icp->poses[k - 1].between(icp->poses[k + 1]);
      const Pose2 next = ref[k].between(ref[k + 1]).inverse() * icp->poses[k].between(icp->poses[k + 1]);
      if (!gross(two) && gross(next)) {
        skip[k + 1] = 1;
        out.reference_suspect.push_back(k + 1);
        ++k;
      }
    }
  }
  out.icp_rpe1_reference_consistent = relative_pose_error(icp->poses, ref, 1, kGrossTransM, kGrossRotDeg, &skip);
}
}  // namespace

LogEval evaluate_log(const Log& log, const mapping::MappingOptions& opt,
                     const std::vector<mapping::Matcher>& matchers) {
  if (log.reference_poses.size() != log.scans.size() || log.scans.size() < 2)
    throw InputError(log.info.source_path, "reference_poses", "log has no reference pose per scan");
  LogEval out;
  out.log = log.info.name;
  if (out.log.empty()) {  // "intel-corrected" from ".../intel-corrected.log.gz"
    out.log = std::filesystem::path(log.info.source_path).filename().string();
    for (const char* ext : {".gz", ".log", ".h5", ".hdf5", ".bag"})
      if (out.log.size() > std::strlen(ext) && out.log.compare(out.log.size() - std::strlen(ext), std::string::npos, ext) == 0)
        out.log.resize(out.log.size() - std::strlen(ext));
  }
  out.scans = log.scans.size();
  for (const auto m : matchers) {
    const mapping::TrajectoryResult t = mapping::build_trajectory(log, m, opt, [&log](std::size_t k) { return tracked_people_at(log, k); });
    MethodEval e;
    e.name = mapping::matcher_name(m);
    e.rpe1 = relative_pose_error(t.poses, log.reference_poses, 1);
    e.rpe10 = relative_pose_error(t.poses, log.reference_poses, 10);
    e.jitter = reference_rotation_jitter(t.poses, log.reference_poses);
    e.ate_m = absolute_trajectory_error(t.poses, log.reference_poses);
    e.ms_per_pair = t.ms_per_pair();
    e.iterations_mean = t.iterations_mean;
    e.warnings = t.warnings;
    e.poses = t.poses;
    e.reports = t.reports;
    e.fused = t.fused;
    e.fusion_gated = t.fusion_gated;
    out.methods.push_back(e);
  }
  // The reference's jitter is read off our ICP's series (scan to scan, its
  // errors nearly independent from pair to pair); the other matchers' own
  // sd is taken with it. Dead reckoning's series cannot tell it on the
  // Radish logs: their odometry increment is taken relative to the
  // reference pose of scan k (shared/data README), so its error holds the
  // jitter of one pose, not the difference of two.
  for (const auto& m : out.methods)
    if (m.name == "icp")
      for (auto& o : out.methods)
        if (o.name != "icp" && o.name != "odometry")
          o.jitter = reference_rotation_jitter(o.poses, log.reference_poses, m.jitter.sigma_deg);
  find_reference_suspects(log, opt, out);
  return out;
}

}  // namespace tagalong::eval
