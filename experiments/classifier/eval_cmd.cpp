// `tagalong eval`: metrics of a model on Daimler test sets, ROC CSV and PNG.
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

struct EvalCmdOptions {
  std::string model, daimler, sets = "T1", roc;
  int threads = 0;
  std::uint64_t seed = 1;
  bool json = false;
};

int run_eval(const EvalCmdOptions& o) {
  const BoostedModel m = load_model(o.model);
  const fs::path model_dir = fs::absolute(o.model).parent_path();
  bool synthetic = false;
  const std::string dir = resolve_daimler_dir(o.daimler, (model_dir / "synthetic-daimler").string(), o.seed, synthetic);
  const std::vector<std::string> sets = split_sets(o.sets, "--sets");
  const ScoredSet s = score_sets(m, dir, sets, o.threads > 0 ? o.threads : default_threads());
  const BinaryMetrics x = binary_metrics(s.scores, s.labels);
  const std::string prefix =
      o.roc.empty() ? (fs::path(o.model).parent_path() / fs::path(o.model).stem()).string() + "-eval-roc" : o.roc;
  const auto roc = roc_curve(s.scores, s.labels);
  write_roc_csv(prefix + ".csv", roc);
  write_roc_png(prefix + ".png", {{"real_adaboost", roc}}, "ROC on " + o.sets);
  if (o.json) {
    std::cout << x.to_json().dump() << "\n";
    return 0;
  }
  std::printf("data: %s%s, sets %s\n", dir.c_str(), synthetic ? " (embedded synthetic set)" : "", o.sets.c_str());
  std::printf("accuracy %.4f  eer %.4f  auc %.4f  dr@fpr0.01 %.4f  dr@fpr0.05 %.4f  n %zu\n", x.accuracy, x.eer, x.auc,
              x.dr_at_fpr_001, x.dr_at_fpr_005, x.n);
  std::printf("roc: %s.csv, %s.png\n", prefix.c_str(), prefix.c_str());
  return 0;
}

CommandRegistrar reg{"eval", "Evaluate a classifier model on Daimler test sets", [](CLI::App& sub) {
                       auto o = std::make_shared<EvalCmdOptions>();
                       sub.add_option("--model", o->model, "Model file written by tagalong train")->required();
                       sub.add_option("--daimler", o->daimler,
                                      "Daimler folder (default: ../shared/data/daimler, else the embedded synthetic set)");
                       sub.add_option("--sets", o->sets, "Test sets, comma-separated (pooled)")->capture_default_str();
                       sub.add_option("--roc", o->roc, "Prefix of the ROC CSV and PNG (default: beside the model)");
                       sub.add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
                       sub.add_option("--seed", o->seed, "Seed of the embedded synthetic set")->capture_default_str();
                       sub.add_flag("--json", o->json, "Print one JSON object: accuracy, eer, auc, dr_at_fpr_0.01, dr_at_fpr_0.05, n");
                       return [o] { return run_eval(*o); };
                     }};

}  // namespace
}  // namespace tagalong
