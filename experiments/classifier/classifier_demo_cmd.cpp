// Demo stage 10 "classifier": trains and evaluates the HOG Real AdaBoost
// classifier (real Daimler crops where ../shared/data/daimler exists, else the
// embedded synthetic set) and hands the model to the later stages.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "experiments/classifier/classifier_inputs.hpp"
#include "experiments/demo_stage.hpp"
#include "train/classifier_pipeline.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

void run_classifier_stage(DemoContext& ctx) {
  const fs::path dir = fs::path(ctx.out_dir) / "classifier";
  fs::create_directories(dir);
  const std::string shared = ctx.data_dir.empty() ? "" : (fs::path(ctx.data_dir) / "daimler").string();
  const bool real = !shared.empty() && fs::is_directory(shared);
  bool synthetic = false;
  TrainRequest req;
  req.daimler_dir = real ? shared
                         : resolve_daimler_dir("", (dir / "synthetic-daimler").string(), ctx.seed, synthetic,
                                               ctx.quick ? 150 : 400);
  req.sets = {"1", "2", "3"};
  req.test_sets = {"T1"};
  req.threads = ctx.threads;
  req.progress = false;
  // Quick: a subset and fewer weak learners; full: everything (real data:
  // 29,400 crops, 500 weak learners, well within a few minutes).
  req.boost.weak = ctx.quick ? 60 : 500;
  if (real && ctx.quick) req.max_per_class = 300;
  const TrainReport r = run_training(req);
  const std::string model = (dir / "model.h5").string();
  save_model(r.model, model);
  write_roc_csv((dir / "roc-T1.csv").string(), r.methods.front().roc.at("T1"));
  write_roc_png((dir / "roc-T1.png").string(), {{"real_adaboost", r.methods.front().roc.at("T1")}}, "ROC on T1");
  ctx.artifacts["model"] = model;
  const BinaryMetrics& m = r.methods.front().test.at("T1");
  std::ostream& rep = *ctx.report;
  rep << "## Classifier (HOG + Real AdaBoost, section 3.3)\n\n"
      << "Data: " << (real ? "Daimler " + req.daimler_dir : std::string("embedded synthetic pedestrian set")) << ", sets 1,2,3"
      << (req.max_per_class ? " (first " + std::to_string(req.max_per_class) + " per set and class)" : std::string())
      << ": " << r.train_samples << " crops; " << r.model.weak_count() << " " << weak_kind_name(r.model.kind) << " weak learners, " << r.model.bins
      << " bins.\n\n"
      << "Training time " << std::fixed << std::setprecision(2) << r.hog_seconds + r.quantise_seconds + r.boost_seconds
      << " s (HOG " << r.hog_seconds << " s, boosting " << r.boost_seconds << " s, " << ctx.threads << " threads).\n\n"
      << "| test set | accuracy | EER | DR at 1% FPR | DR at 5% FPR | n |\n|---|---|---|---|---|---|\n"
      << std::setprecision(4) << "| T1 | " << m.accuracy << " | " << m.eer << " | " << m.dr_at_fpr_001 << " | "
      << m.dr_at_fpr_005 << " | " << m.n << " |\n\n"
      << "Model: `" << model << "`; ROC: `classifier/roc-T1.png`.\n\n";
  rep.unsetf(std::ios::fixed);
}

DemoStageRegistrar reg{10, "classifier", run_classifier_stage};

}  // namespace
}  // namespace tagalong
