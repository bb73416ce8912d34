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
  double ate_m = 0;
  double ms_per_pair = 0;
  double iterations_mean = 0;
  mapping::TrajectoryWarnings warnings;
  std::vector<Pose2> poses;                   // the estimated trajectory
  std::vector<mapping::PairReport> reports;   // per pair, when matched
};

struct LogEval {
  std::string log;
  std::size_t scans = 0;
  std::vector<MethodEval> methods;
};

LogEval evaluate_log(const Log& log, const mapping::MappingOptions& opt,
                     const std::vector<mapping::Matcher>& matchers);

}  // namespace tagalong::eval
