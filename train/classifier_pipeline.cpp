#include "train/classifier_pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "train/baselines.hpp"

namespace tagalong {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void note(bool on, const std::string& s) {
  if (on) std::cerr << "[train] " << s << "\n";
}

}  // namespace

nlohmann::json TrainReport::to_json() const {
  nlohmann::json methods_j = nlohmann::json::array();
  for (const MethodResult& m : methods) {
    nlohmann::json test = nlohmann::json::object();
    for (const auto& [set, metrics] : m.test) test[set] = metrics.to_json();
    methods_j.push_back({{"name", m.name}, {"train_seconds", m.train_seconds}, {"weak", m.weak}, {"test", test}});
  }
  return {{"methods", methods_j},
          {"train_samples", train_samples},
          {"train_positives", train_positives},
          {"seconds", {{"load", load_seconds}, {"hog", hog_seconds}, {"quantise", quantise_seconds}, {"boost", boost_seconds},
                       {"bootstrap", bootstrap_seconds}}},
          {"bootstrap_negatives", mined_negatives},
          {"train_error", model.metrics.count("train_error") ? model.metrics.at("train_error") : 0.0},
          {"training_digest", model.training_digest}};
}

TrainReport run_training(const TrainRequest& req) {
  TrainReport r;
  DaimlerOptions dopt;
  dopt.crop = req.hog.window;
  dopt.mirror_positives = req.mirror_positives;
  dopt.max_per_class = req.max_per_class;
  dopt.threads = req.threads;
  // Test sets are checked before the long work starts.
  for (const auto& s : req.test_sets) (void)split_sets(s, "--test-sets");

  auto t0 = Clock::now();
  LabelledCrops train = load_daimler(req.daimler_dir, req.sets, dopt);
  if (req.jitter.enabled()) {
    const std::size_t before = train.labels.size();
    train = add_jittered_copies(train, req.jitter, req.threads);
    note(req.progress, "jitter: " + std::to_string(train.labels.size() - before) + " jittered copies added");
  }
  r.load_seconds = since(t0);
  r.train_samples = train.labels.size();
  r.train_positives = train.positives();
  note(req.progress, "loaded " + std::to_string(r.train_samples) + " crops (" + std::to_string(r.train_positives) +
                         " pedestrians) in " + std::to_string(r.load_seconds) + " s");

  t0 = Clock::now();
  FeatureMatrix f = hog_features(train.images, req.hog, req.threads);
  r.hog_seconds = since(t0);
  std::vector<std::int8_t> labels = train.labels;
  std::vector<std::string> files = train.files;
  BoostOptions bo = req.boost;
  bo.threads = req.threads;
  auto boost_once = [&](const std::string& label) {
    auto tq = Clock::now();
    const QuantisedFeatures q = quantise_features(f, bo.bins, req.threads, bo.range_quantile);
    const double qs = since(tq);
    tq = Clock::now();
    Progress prog(label, std::size_t(bo.weak));
    BoostResult br = train_real_adaboost(q, labels, req.hog, bo, [&](int) { prog.tick(); });
    prog.finish();
    return std::make_pair(std::move(br), std::make_pair(qs, since(tq)));
  };
  {
    auto [br, secs] = boost_once("real adaboost");
    r.quantise_seconds = secs.first;
    r.boost_seconds = secs.second;
    r.model = std::move(br.model);
  }
  note(req.progress, "boosted " + std::to_string(bo.weak) + " weak learners in " + std::to_string(r.boost_seconds) +
                         " s (HOG " + std::to_string(r.hog_seconds) + " s), training error " +
                         std::to_string(r.model.metrics["train_error"]));
  if (!req.bootstrap.frames_dir.empty()) {
    t0 = Clock::now();
    for (int round = 0; round < req.bootstrap.rounds; ++round) {
      const MinedNegatives mined = mine_hard_negatives(r.model, req.bootstrap, req.threads);
      r.mined_negatives.push_back(mined.crops.size());
      note(req.progress, "bootstrap round " + std::to_string(round + 1) + ": " + std::to_string(mined.false_positives) +
                             " false positives in " + std::to_string(mined.windows_scanned) + " windows of " +
                             std::to_string(mined.frames) + " frames; adding " + std::to_string(mined.crops.size()));
      if (mined.crops.empty()) break;
      const FeatureMatrix extra = hog_features(mined.crops, req.hog, req.threads);
      f.values.insert(f.values.end(), extra.values.begin(), extra.values.end());
      f.rows += extra.rows;
      labels.insert(labels.end(), std::size_t(extra.rows), std::int8_t(-1));
      for (const auto& n : mined.names) files.push_back("bootstrap" + std::to_string(round + 1) + "/" + n);
      auto [br, secs] = boost_once("bootstrap retrain");
      r.model = std::move(br.model);
    }
    r.bootstrap_seconds = since(t0);
    r.model.metrics["bootstrap_seconds"] = r.bootstrap_seconds;
    r.model.metrics["bootstrap_negatives"] = double(f.rows) - double(train.labels.size());
  }
  r.model.training_digest = file_list_digest(files);
  r.model.metrics["train_seconds"] = r.hog_seconds + r.quantise_seconds + r.boost_seconds;
  r.model.metrics["hog_seconds"] = r.hog_seconds;
  r.model.metrics["boost_seconds"] = r.boost_seconds;
  r.model.metrics["train_samples"] = double(f.rows);

  MethodResult ours{"real_adaboost", r.hog_seconds + r.quantise_seconds + r.boost_seconds + r.bootstrap_seconds, bo.weak, {}, {}};
  std::vector<std::unique_ptr<ScoreModel>> baselines;
  std::vector<MethodResult> base_results;
  if (req.compare) {
    const int cvw = req.cv_boost_weak < 0 ? bo.weak : req.cv_boost_weak;
    note(req.progress, "training cv::ml::Boost REAL with " + std::to_string(cvw) + " stumps on the same features");
    t0 = Clock::now();
    baselines.push_back(train_cv_boost_real(f, labels, cvw));
    base_results.push_back({"cv_boost_real", r.hog_seconds + since(t0), cvw, {}, {}});
    note(req.progress, "  done in " + std::to_string(base_results.back().train_seconds) + " s; training linear SVM");
    t0 = Clock::now();
    baselines.push_back(train_linear_svm(f, labels));
    base_results.push_back({"linear_svm", r.hog_seconds + since(t0), 0, {}, {}});
    note(req.progress, "  done in " + std::to_string(base_results.back().train_seconds) + " s");
  }

  for (const std::string& set : req.test_sets) {
    DaimlerOptions topt = dopt;
    topt.mirror_positives = false;
    const LabelledCrops test = load_daimler(req.daimler_dir, {set}, topt);
    const FeatureMatrix tf = hog_features(test.images, req.hog, req.threads);
    std::vector<double> s(static_cast<std::size_t>(tf.rows));
    for (int i = 0; i < tf.rows; ++i) s[std::size_t(i)] = r.model.score(tf.row(i));
    ours.test[set] = binary_metrics(s, test.labels);
    ours.roc[set] = roc_curve(s, test.labels);
    for (std::size_t b = 0; b < baselines.size(); ++b) {
      const std::vector<double> bs = baselines[b]->scores(tf);
      base_results[b].test[set] = binary_metrics(bs, test.labels);
      base_results[b].roc[set] = roc_curve(bs, test.labels);
    }
  }
  r.methods.push_back(std::move(ours));
  for (auto& b : base_results) r.methods.push_back(std::move(b));
  return r;
}

ScoredSet score_sets(const BoostedModel& model, const std::string& daimler_dir, const std::vector<std::string>& sets,
                     int threads) {
  DaimlerOptions opt;
  opt.crop = model.hog.window;
  opt.threads = threads;
  const LabelledCrops test = load_daimler(daimler_dir, sets, opt);
  const FeatureMatrix f = hog_features(test.images, model.hog, threads);
  ScoredSet out;
  out.labels = test.labels;
  out.scores.resize(std::size_t(f.rows));
  for (int i = 0; i < f.rows; ++i) out.scores[std::size_t(i)] = model.score(f.row(i));
  return out;
}

std::string format_compare_table(const TrainReport& r) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %5s %9s %6s %9s %8s %8s %8s %8s %7s\n", "method", "weak", "train_s", "set",
                "accuracy", "eer", "auc", "dr@1%", "dr@5%", "n");
  o << line;
  for (const MethodResult& m : r.methods) {
    if (m.test.empty()) {
      std::snprintf(line, sizeof line, "%-14s %5d %9.2f\n", m.name.c_str(), m.weak, m.train_seconds);
      o << line;
    }
    for (const auto& [set, x] : m.test) {
      std::snprintf(line, sizeof line, "%-14s %5d %9.2f %6s %9.4f %8.4f %8.4f %8.4f %8.4f %7zu\n", m.name.c_str(), m.weak,
                    m.train_seconds, set.c_str(), x.accuracy, x.eer, x.auc, x.dr_at_fpr_001, x.dr_at_fpr_005, x.n);
      o << line;
    }
  }
  return o.str();
}

}  // namespace tagalong
