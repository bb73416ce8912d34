#pragma once
// Evaluation of the mapping front-end on one log with reference poses:
// odometry, our ICP and PCL's ICP side by side.
#include <string>
#include <vector>

#include "core/log.hpp"
#include "experiments/mapping/trajectory_eval.hpp"
#include "mapping/trajectory_builder.hpp"

namespace tagalong::eval {

struct MethodEval {
  std::string name;
  RpeStats rpe1, rpe10;
  ReferenceJitter jitter;  // the reference's heading jitter seen through this method's RPE1 errors
  double ate_m = 0;
  double ms_per_pair = 0;
  double iterations_mean = 0;
  mapping::TrajectoryWarnings warnings;
  std::vector<Pose2> poses;                   // the estimated trajectory
  std::vector<mapping::PairReport> reports;   // per pair, when matched
  std::size_t fused = 0, fusion_gated = 0;   // icp: matches fused with odometry, or outside the gate
};

struct LogEval {
  std::string log;
  std::size_t scans = 0;
  std::vector<MethodEval> methods;
  // Consecutive pairs (index of the later scan) where the reference's own
  // motion contradicts the scans: our ICP is grossly off the reference, PCL's
  // ICP (an independent matcher) agrees with ours within the gross bounds,
  // and the scans overlay clearly better at our motion than at the
  // reference's (correlative score >= 0.1 higher, 1 = every point on a
  // reference point); and the pair after such a pair when our two-step
  // motion across both agrees with the reference's (the reference's pose in
  // between alone is off). Empty unless our ICP was evaluated.
  std::vector<std::size_t> reference_suspect;
  RpeStats icp_rpe1_reference_consistent;  // our ICP's RPE1 without those pairs
};

LogEval evaluate_log(const Log& log, const mapping::MappingOptions& opt,
                     const std::vector<mapping::Matcher>& matchers);

}  // namespace tagalong::eval
