#include "experiments/mapping/map_eval.hpp"

#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "experiments/mapping/removal_check.hpp"

namespace tagalong::eval {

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
    e.ate_m = absolute_trajectory_error(t.poses, log.reference_poses);
    e.ms_per_pair = t.ms_per_pair();
    e.iterations_mean = t.iterations_mean;
    e.warnings = t.warnings;
    e.poses = t.poses;
    e.reports = t.reports;
    out.methods.push_back(e);
  }
  return out;
}

}  // namespace tagalong::eval
