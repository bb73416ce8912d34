#pragma once
// The steps `tagalong train`, `eval`, the demo stage and the benchmark share:
// load Daimler sets, extract HOG once, boost, optionally train the OpenCV
// baselines on the identical features, and evaluate on test sets.
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "train/bootstrap.hpp"
#include "train/daimler.hpp"
#include "train/evaluation.hpp"
#include "train/features.hpp"
#include "train/jitter.hpp"
#include "train/real_adaboost.hpp"

namespace tagalong {

struct TrainRequest {
  std::string daimler_dir;
  std::vector<std::string> sets{"1", "2", "3"};
  std::vector<std::string> test_sets;  // evaluated after training (empty: none)
  HogParams hog;
  BoostOptions boost;
  bool mirror_positives = false;
  std::size_t max_per_class = 0;  // per set and class; 0 = all
  JitterOptions jitter;           // jittered copies of the training crops (never of test sets)
  int threads = 1;
  bool compare = false;     // also train cv::ml::Boost REAL and a linear SVM
  int cv_boost_weak = -1;   // weak learners for cv::ml::Boost; < 0: same as boost.weak
  bool progress = true;
  // Bootstrapping: when frames_dir is set, `rounds` retrainings each adding
  // the hard negatives mined from the frames (the baselines then train on
  // the same enlarged set).
  BootstrapOptions bootstrap;
};

struct MethodResult {
  std::string name;  // real_adaboost | cv_boost_real | linear_svm
  double train_seconds = 0;
  int weak = 0;      // weak learners (0 for the SVM)
  std::map<std::string, BinaryMetrics> test;
  std::map<std::string, std::vector<RocPoint>> roc;
};

struct TrainReport {
  BoostedModel model;
  std::size_t train_samples = 0, train_positives = 0;
  double load_seconds = 0, hog_seconds = 0, quantise_seconds = 0, boost_seconds = 0;
  double bootstrap_seconds = 0;           // mining + retraining
  std::vector<std::size_t> mined_negatives;  // per bootstrap round
  std::vector<MethodResult> methods;  // real_adaboost first
  nlohmann::json to_json() const;     // {"methods": [...], ...}
};

TrainReport run_training(const TrainRequest& req);

// Scores of the model on the given sets of a Daimler folder (pooled), with labels.
struct ScoredSet {
  std::vector<double> scores;
  std::vector<std::int8_t> labels;
};
ScoredSet score_sets(const BoostedModel& model, const std::string& daimler_dir, const std::vector<std::string>& sets,
                     int threads);

// Formats the --compare table (one row per method and test set).
std::string format_compare_table(const TrainReport& r);

}  // namespace tagalong
