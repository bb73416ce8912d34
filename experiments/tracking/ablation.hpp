#pragma once
// The cue ablation batch: every cue subset over every log, one result file
// per (log, subset) pair written under a temporary name and renamed, so a
// killed batch keeps what it finished and a rerun skips it; then a merge into
// one table (CSV, Markdown, JSON) with 95 % confidence intervals across logs
// and a per-family breakdown.
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "tracking/cue_set.hpp"

namespace tagalong::ablation {

struct Options {
  std::string logs_dir;   // every *.h5 file in it, sorted by name
  std::string config;     // base config for the tracker + section `ablation`
  std::string out_dir;
  std::string model;      // "" = no HOG classifier (subsets with H then fail, recorded)
  int threads = 1;
  std::vector<tracking::CueSet> subsets = tracking::CueSet::all_subsets();
  std::uint64_t seed = 1;
  double match_radius_m = 0.3;
  int swap_min_frames = 5;  // see track::RunOptions::swap_min_frames
  // Testing aid: end the process abruptly (no cleanup) once this many pairs
  // are done in this run, as a kill would; 0 = off.
  std::size_t stop_after = 0;
};

// configs/ablation.yaml of the source tree when it is there, else "" (then the
// batch uses the paper's defaults with eval_scope: all, as that file does).
std::string default_config();

// Reads section `ablation` (subsets, seed, match_radius_m, swap_min_frames) of the config.
Options options_from_config(const std::string& config_path, Options base);

struct BatchStats {
  std::size_t pairs = 0, run = 0, skipped = 0, failed = 0;
};
// Runs the missing pairs with OpenMP over pairs (dynamic schedule).
BatchStats run_batch(const Options& o);

// Reads every result file of out_dir/results and writes out_dir/ablation.csv,
// ablation.md, by_family.csv; returns the JSON of the issue:
// {"subsets": [{"cues", "logs", "failed", "table1", "table1_ci", "mean_error_m",
// "p95_error_m", "within_0_3m", "swaps", "losses", "recoveries"}]}.
nlohmann::json merge(const Options& o, std::string* markdown = nullptr);

// Result file of a pair.
std::string result_path(const std::string& out_dir, const std::string& log_file, const tracking::CueSet& cues);
// 95 % confidence interval of the mean of `v` (Student t); {NaN, NaN} when
// fewer than two values.
std::pair<double, double> mean_ci95(const std::vector<double>& v);

}  // namespace tagalong::ablation
