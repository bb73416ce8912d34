// `tagalong train`: Real AdaBoost on HOG of Daimler crops -> one HDF5 model;
// with --compare also cv::ml::Boost REAL and a linear SVM on the same features.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/classifier/classifier_inputs.hpp"
#include "experiments/paths.hpp"
#include "train/classifier_pipeline.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

struct TrainCmdOptions {
  std::string daimler, sets = "1,2,3", out = "model.h5", config, test_sets, bootstrap_frames;
  int bootstrap_rounds = 1;
  std::size_t bootstrap_max = 10000;
  int weak = -1, bins = -1, threads = 0, cv_boost_weak = -1;
  std::size_t max_per_class = 0;
  std::uint64_t seed = 1;
  bool compare = false, json = false, mirror = false;
};

std::string stem_of(const std::string& path) {
  fs::path p(path);
  return (p.parent_path() / p.stem()).string();
}

int run_train(const TrainCmdOptions& o) {
  const ClassifierConfig cfg = load_classifier_config(o.config);
  TrainRequest req;
  req.hog = cfg.hog;
  req.boost = cfg.boost;
  req.jitter = cfg.jitter;
  if (o.weak >= 0) {
    if (o.weak < 1) throw InputError("", "--weak", "must be at least 1");
    req.boost.weak = o.weak;
  }
  if (o.bins >= 0) {
    if (o.bins < 2 || o.bins > 256) throw InputError("", "--bins", "must be in 2..256");
    req.boost.bins = o.bins;
  }
  const fs::path out_dir = fs::absolute(o.out).parent_path();
  fs::create_directories(out_dir);
  bool synthetic = false;
  req.daimler_dir = resolve_daimler_dir(o.daimler, (out_dir / "synthetic-daimler").string(), o.seed, synthetic);
  req.sets = split_sets(o.sets, "--sets");
  if (!o.test_sets.empty()) req.test_sets = split_sets(o.test_sets, "--test-sets");
  if (o.compare && req.test_sets.empty()) req.test_sets = {"T1"};
  req.threads = o.threads > 0 ? o.threads : default_threads();
  req.compare = o.compare;
  req.cv_boost_weak = o.cv_boost_weak;
  req.mirror_positives = o.mirror;
  req.max_per_class = o.max_per_class;
  req.bootstrap.frames_dir = o.bootstrap_frames;
  if (o.bootstrap_rounds < 1) throw InputError("", "--bootstrap-rounds", "must be at least 1");
  req.bootstrap.rounds = o.bootstrap_rounds;
  req.bootstrap.max_negatives = o.bootstrap_max;
  const TrainReport r = run_training(req);
  save_model(r.model, o.out);
  for (const std::string& set : req.test_sets) {
    std::vector<RocCurveToDraw> curves;
    for (const MethodResult& m : r.methods) curves.push_back({m.name, m.roc.at(set)});
    write_roc_csv(stem_of(o.out) + "-roc-" + set + ".csv", r.methods.front().roc.at(set));
    write_roc_png(stem_of(o.out) + "-roc-" + set + ".png", curves, "ROC on set " + set);
  }
  if (o.json) {
    nlohmann::json j = r.to_json();
    j["model"] = o.out;
    j["daimler"] = req.daimler_dir;
    j["synthetic_data"] = synthetic;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "data: " << req.daimler_dir << (synthetic ? " (embedded synthetic set)" : "") << ", sets " << o.sets
            << ": " << r.train_samples << " crops (" << r.train_positives << " pedestrians)\n"
            << "model: " << o.out << " (" << r.model.weak_count() << " " << weak_kind_name(r.model.kind)
            << " weak learners, " << r.model.bins << " bins"
            << (r.model.joint() ? " (joint " + std::to_string(r.model.joint_bins) + " x " + std::to_string(r.model.joint_bins) + ")" : "")
            << ", training error " << r.model.metrics.at("train_error") << ")\n"
            << "time: load " << r.load_seconds << " s, HOG " << r.hog_seconds << " s, quantise " << r.quantise_seconds
            << " s, boosting " << r.boost_seconds << " s (" << req.threads << " threads)\n";
  for (std::size_t k = 0; k < r.mined_negatives.size(); ++k)
    std::cout << "bootstrap round " << k + 1 << ": " << r.mined_negatives[k] << " hard negatives added\n";
  if (!r.mined_negatives.empty()) std::cout << "bootstrapping took " << r.bootstrap_seconds << " s\n";
  if (!req.test_sets.empty()) std::cout << "\n" << format_compare_table(r);
  return 0;
}

CommandRegistrar reg{
    "train", "Train the Real AdaBoost HOG pedestrian classifier on Daimler crops", [](CLI::App& sub) {
      auto o = std::make_shared<TrainCmdOptions>();
      sub.add_option("--daimler", o->daimler,
                     "Daimler folder (sets 1,2,3,T1,T2 with ped_examples/, non-ped_examples/); default: "
                     "../shared/data/daimler, else an embedded synthetic set");
      sub.add_option("--sets", o->sets, "Training sets, comma-separated")->capture_default_str();
      sub.add_option("--weak", o->weak, "Number of weak learners (default: config boost.weak = 500)");
      sub.add_option("--bins", o->bins, "Bins per weak learner (default: config boost.bins = 16)");
      sub.add_option("--out", o->out, "Model file (HDF5)")->capture_default_str();
      sub.add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
      sub.add_option("--seed", o->seed, "Seed of the embedded synthetic set (training itself has no randomness)")
          ->capture_default_str();
      sub.add_option("--config", o->config, "YAML config with sections hog, boost and jitter (default: paper values)");
      sub.add_flag("--compare", o->compare, "Also train cv::ml::Boost REAL and a linear SVM on the same features");
      sub.add_option("--cv-boost-weak", o->cv_boost_weak, "Stumps for cv::ml::Boost (default: --weak)");
      sub.add_option("--test-sets", o->test_sets, "Evaluate on these sets after training (default with --compare: T1)");
      sub.add_flag("--mirror", o->mirror, "Add left-right mirrored pedestrians");
      sub.add_option("--max-per-class", o->max_per_class, "Use at most N crops per set and class (0: all)");
      sub.add_option("--bootstrap-frames", o->bootstrap_frames,
                     "Pedestrian-free full frames (e.g. ../shared/data/daimler-frames): retrain with mined hard negatives");
      sub.add_option("--bootstrap-rounds", o->bootstrap_rounds, "Bootstrapping retrainings")->capture_default_str();
      sub.add_option("--bootstrap-max", o->bootstrap_max, "Hard negatives added per round")->capture_default_str();
      sub.add_flag("--json", o->json, "Print one JSON object");
      return [o] { return run_train(*o); };
    }};

}  // namespace
}  // namespace tagalong
