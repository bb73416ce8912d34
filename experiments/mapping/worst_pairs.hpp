#pragma once
// Diagnosis of a matcher on a log with reference poses: the consecutive
// pairs with the largest errors, listed with what the matcher said, and
// optionally drawn (reference scan, current scan at the reference motion,
// at the odometry seed and at the estimate) to see why they failed.
#include <ostream>
#include <string>

#include "core/log.hpp"
#include "experiments/mapping/map_eval.hpp"

namespace tagalong::eval {

// Each listed pair is also matched by our ICP seeded at the reference motion.
// `method` and `odometry` are evaluations of the same log. Pairs are ranked by
// max(trans / 0.2 m, rot / 5 deg) (the gross bounds). Writes
// `DIR/LOG_pairK.png` per listed pair when dump_dir is not empty.
void report_worst_pairs(const Log& log, const std::string& log_name, const MethodEval& method,
                        const MethodEval& odometry, std::size_t count, const std::string& dump_dir, std::ostream& out,
                        const mapping::MappingOptions& opt);

}  // namespace tagalong::eval
