// `tagalong bench-classifier`: the figures, each beside its baseline
// in the same run: training time for the weak learners incl. HOG extraction,
// time per weak learner vs cv::ml::Boost REAL, T1 EER vs a linear SVM, and
// windows per second scored from a precomputed image vs per-window HOG.
// Wall and CPU seconds are both printed: on a shared machine the wall time
// depends on the other jobs, the CPU time much less.
#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#include <sys/resource.h>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "experiments/classifier/classifier_inputs.hpp"
#include "experiments/paths.hpp"
#include "train/baselines.hpp"
#include "train/classifier_pipeline.hpp"
#include "train/synthetic_daimler.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

struct Timer {
  std::chrono::steady_clock::time_point w0 = std::chrono::steady_clock::now();
  double c0 = cpu_now();
  static double cpu_now() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  double t0 = thread_now();
  // CPU of the calling thread only: idle OpenMP workers spin for a while
  // after a parallel region, which process CPU time would count.
  static double thread_now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(); }
  double cpu() const { return cpu_now() - c0; }
  double thread_cpu() const { return thread_now() - t0; }
};

constexpr int kFigureWeak = 500;  // the training-time figure

struct BenchOptions {
  std::string daimler, frames, config;
  int threads = 2, weak = -1, cv_boost_weak = 20;
  bool svm = true, json = false;
  std::uint64_t seed = 1;
};

cv::Mat bench_frame(const std::string& frames_dir, std::uint64_t seed, std::string& source) {
  if (!frames_dir.empty() && fs::is_directory(frames_dir)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(frames_dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      cv::Mat img = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
      if (!img.empty() && img.cols >= 640) {
        source = f.string();
        return img;
      }
    }
  }
  // No real frame: tile rendered backgrounds into 640x480.
  source = "synthetic 640x480";
  cv::Mat img(480, 640, CV_8UC1);
  for (int y = 0; y < 480; y += 36)
    for (int x = 0; x < 640; x += 18) {
      const cv::Mat t = render_synthetic_background(derive_seed(seed, std::uint64_t(x), std::uint64_t(y)), {18, 36});
      const cv::Rect r = cv::Rect(x, y, 18, 36) & cv::Rect(0, 0, 640, 480);
      t(cv::Rect(0, 0, r.width, r.height)).copyTo(img(r));
    }
  return img;
}

int run_bench(const BenchOptions& o) {
  const ClassifierConfig cfg = load_classifier_config(o.config);
  BoostOptions bo = cfg.boost;
  if (o.weak > 0) bo.weak = o.weak;
  bo.threads = std::max(1, o.threads);
  bool synthetic = false;
  const std::string dir = resolve_daimler_dir(o.daimler, "bench-synthetic-daimler", o.seed, synthetic);
  nlohmann::json j;
  j["daimler"] = dir;
  j["synthetic_data"] = synthetic;
  j["threads"] = bo.threads;
  auto say = [&](const std::string& s) { std::cerr << "[bench] " << s << std::endl; };

  DaimlerOptions dopt;
  dopt.crop = cfg.hog.window;
  dopt.threads = bo.threads;
  Timer t;
  const LabelledCrops train = load_daimler(dir, {"1", "2", "3"}, dopt);
  const double load_wall = t.wall(), load_cpu = t.cpu();
  say("loaded " + std::to_string(train.labels.size()) + " training crops");
  t = Timer();
  const FeatureMatrix f = hog_features(train.images, cfg.hog, bo.threads);
  const double hog_wall = t.wall(), hog_cpu = t.cpu();
  t = Timer();
  const QuantisedFeatures q = quantise_features(f, bo.bins, bo.threads, bo.range_quantile);
  const double quant_wall = t.wall(), quant_cpu = t.cpu();
  // The figure is the time for 500 weak learners; a config may train
  // more (the EER is printed for both), so the clock is read at round 500.
  const int fig_weak = std::min(kFigureWeak, bo.weak);
  double boost_wall = 0, boost_cpu = 0;
  t = Timer();
  BoostResult br = train_real_adaboost(q, train.labels, cfg.hog, bo, [&](int r) {
    if (r + 1 == fig_weak) boost_wall = t.wall(), boost_cpu = t.cpu();
  });
  const double boost_all_wall = t.wall();
  say("boosted " + std::to_string(bo.weak) + " weak learners");

  // One plain pass over the quantised matrix (one thread): the floor a
  // boosting round cannot go below.
  t = Timer();
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < q.codes.size(); ++i) sum += q.codes[i];
  const double pass_cpu = t.thread_cpu();
  j["checksum"] = sum;
  // One boosting round on one thread, for the per-round CPU cost.
  BoostOptions one = bo;
  one.threads = 1;
  one.weak = 5;
  t = Timer();
  (void)train_real_adaboost(q, train.labels, cfg.hog, one);
  const double round_cpu_1thread = t.thread_cpu() / 5;

  const LabelledCrops test = load_daimler(dir, {"T1"}, dopt);
  const FeatureMatrix tf = hog_features(test.images, cfg.hog, bo.threads);
  std::vector<double> s(static_cast<std::size_t>(tf.rows)), s_fig(s.size());
  for (int i = 0; i < tf.rows; ++i) {
    s[std::size_t(i)] = br.model.score(tf.row(i));
    s_fig[std::size_t(i)] = br.model.score(tf.row(i), fig_weak);
  }
  const BinaryMetrics ours = binary_metrics(s, test.labels), ours_fig = binary_metrics(s_fig, test.labels);

  say("training cv::ml::Boost REAL with " + std::to_string(o.cv_boost_weak) + " stumps");
  t = Timer();
  const auto cvb = train_cv_boost_real(f, train.labels, o.cv_boost_weak);
  const double cvb_wall = t.wall(), cvb_cpu = t.cpu();
  const BinaryMetrics cvb_m = binary_metrics(cvb->scores(tf), test.labels);
  BinaryMetrics svm_m;
  double svm_wall = 0, svm_cpu = 0;
  if (o.svm) {
    say("training linear SVM");
    t = Timer();
    const auto svm = train_linear_svm(f, train.labels);
    svm_wall = t.wall();
    svm_cpu = t.cpu();
    svm_m = binary_metrics(svm->scores(tf), test.labels);
  }

  // Scoring speed on one core: all windows of a frame from one precomputed
  // level, vs computing each window's HOG on its own (cv::HOGDescriptor).
  std::string frame_src;
  const std::string frames_dir = o.frames.empty() ? data_subdir(default_data_dir(), "daimler-frames") : o.frames;
  const cv::Mat frame = bench_frame(frames_dir, o.seed, frame_src);
  t = Timer();
  const HogLevel level(frame, cfg.hog);
  const double level_wall = t.wall();
  t = Timer();
  std::size_t windows = 0;
  double checksum = 0;
  int reps = 0;
  do {
    const std::vector<float> sc = br.model.score_all_windows(level);
    windows += sc.size();
    checksum += sc.empty() ? 0 : sc[0];
    ++reps;
  } while (t.thread_cpu() < 1.0);
  const double scan_cpu = t.thread_cpu();
  const double windows_per_s = double(windows) / scan_cpu;
  // Region path through a pyramid, random person-sized boxes.
  t = Timer();
  const HogImage pyramid(frame, cfg.hog, {36, 480, 1.1});
  const double pyramid_wall = t.wall();
  Rng rng(o.seed);
  std::vector<cv::Rect> boxes;
  for (int k = 0; k < 20000; ++k) {
    const int h = 36 + int(rng() % 400), w = h / 2;
    boxes.emplace_back(int(rng() % std::uint64_t(std::max(1, frame.cols - w))), int(rng() % std::uint64_t(std::max(1, frame.rows - h))), w, h);
  }
  t = Timer();
  for (const cv::Rect& b : boxes) checksum += score_region(br.model, pyramid, b);
  const double region_cpu = t.thread_cpu();
  // Baseline: OpenCV HOG per window, then the same model.
  cv::HOGDescriptor cvhog(cfg.hog.window, cfg.hog.block, cfg.hog.block_stride, cfg.hog.cell, cfg.hog.bins, 1,
                          cfg.hog.win_sigma, cv::HOGDescriptor::L2Hys, cfg.hog.l2hys_clip, cfg.hog.gamma_correction,
                          cv::HOGDescriptor::DEFAULT_NLEVELS, cfg.hog.signed_gradient);
  t = Timer();
  std::size_t base_windows = 0;
  std::vector<float> d;
  do {
    for (int k = 0; k < 200; ++k) {
      const cv::Rect r(int(rng() % std::uint64_t(frame.cols - 18)), int(rng() % std::uint64_t(frame.rows - 36)), 18, 36);
      cvhog.compute(frame(r).clone(), d);
      checksum += br.model.score(d.data());
      ++base_windows;
    }
  } while (t.thread_cpu() < 1.0);
  const double base_cpu = t.thread_cpu();
  j["scan_checksum"] = checksum;

  const double ours_train_wall = hog_wall + quant_wall + boost_wall, ours_train_cpu = hog_cpu + quant_cpu + boost_cpu;
  const double per_weak_wall = boost_wall / fig_weak, per_weak_cpu = boost_cpu / fig_weak;
  const double cvb_per_wall = cvb_wall / o.cv_boost_weak, cvb_per_cpu = cvb_cpu / o.cv_boost_weak;
  j["train"] = {{"samples", train.labels.size()}, {"weak", fig_weak}, {"config_weak", bo.weak}, {"bins", bo.bins},
                {"weak_kind", weak_kind_name(bo.weak_kind)}, {"joint_bins", bo.joint_bins}, {"joint_candidates", bo.joint_candidates},
                {"descriptor_size", cfg.hog.descriptor_size()}, {"boost_all_weak_wall_s", boost_all_wall},
                {"load_wall_s", load_wall}, {"load_cpu_s", load_cpu},
                {"hog_wall_s", hog_wall}, {"hog_cpu_s", hog_cpu}, {"quantise_wall_s", quant_wall}, {"quantise_cpu_s", quant_cpu},
                {"boost_wall_s", boost_wall}, {"boost_cpu_s", boost_cpu},
                {"total_incl_hog_wall_s", ours_train_wall}, {"total_incl_hog_cpu_s", ours_train_cpu},
                {"target_wall_s", 30}};
  j["per_weak_learner"] = {{"real_adaboost_wall_s", per_weak_wall}, {"real_adaboost_cpu_s", per_weak_cpu},
                           {"cv_boost_real_wall_s", cvb_per_wall}, {"cv_boost_real_cpu_s", cvb_per_cpu},
                           {"cv_boost_real_weak", o.cv_boost_weak},
                           {"speedup_wall", cvb_per_wall / per_weak_wall}, {"speedup_cpu", cvb_per_cpu / per_weak_cpu},
                           {"round_cpu_1thread_s", round_cpu_1thread}, {"plain_pass_cpu_s", pass_cpu},
                           {"round_over_pass", round_cpu_1thread / pass_cpu}};
  j["test_T1"] = {{"real_adaboost", ours.to_json()}, {"real_adaboost_" + std::to_string(fig_weak), ours_fig.to_json()},
                  {"cv_boost_real", cvb_m.to_json()}};
  if (o.svm) {
    j["test_T1"]["linear_svm"] = svm_m.to_json();
    j["linear_svm_train"] = {{"wall_s", svm_wall}, {"cpu_s", svm_cpu}};
  }
  j["scoring"] = {{"frame", frame_src}, {"frame_size", {frame.cols, frame.rows}},
                  {"level_build_wall_s", level_wall}, {"pyramid_build_wall_s", pyramid_wall},
                  {"pyramid_levels", pyramid.levels().size()},
                  {"precomputed_windows_per_cpu_s", windows_per_s},
                  {"regions_per_cpu_s", double(boxes.size()) / region_cpu},
                  {"per_window_cv_hog_windows_per_cpu_s", double(base_windows) / base_cpu}, {"target_windows_per_s", 100000}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("data: %s%s, train sets 1,2,3 (%zu crops), test T1 (%zu), %d threads; machine shared: CPU s beside wall s\n",
              dir.c_str(), synthetic ? " (synthetic)" : "", train.labels.size(), test.labels.size(), bo.threads);
  std::printf("weak learners: %s%s, %d bins per dimension\n\n", weak_kind_name(bo.weak_kind),
              bo.weak_kind == WeakKind::joint
                  ? cv::format(" (pairs, %d x %d joint cells, partners: %s)", bo.joint_bins, bo.joint_bins,
                               bo.joint_candidates ? cv::format("best %d", bo.joint_candidates).c_str() : "all").c_str()
                  : "",
              bo.bins);
  std::printf("%-44s %12s %12s\n", "figure", "ours", "baseline");
  std::printf("%-44s %6.2f wall %10s\n", ("train " + std::to_string(fig_weak) + " weak incl. HOG, s (target < 30)").c_str(),
              ours_train_wall, "");
  if (bo.weak != fig_weak)
    std::printf("%-44s %6.2f wall\n", ("  boosting all " + std::to_string(bo.weak) + " weak (config), s").c_str(), boost_all_wall);
  std::printf("%-44s %6.2f cpu\n", "  same, CPU s (all threads)", ours_train_cpu);
  std::printf("%-44s %6.2f wall\n", "  load crops (imread), s", load_wall);
  std::printf("%-44s %12.5f %12.5f  (cv::ml::Boost REAL, %d stumps) -> %.0fx\n", "time per weak learner, wall s", per_weak_wall,
              cvb_per_wall, o.cv_boost_weak, cvb_per_wall / per_weak_wall);
  std::printf("%-44s %12.5f %12.5f  -> %.0fx\n", "time per weak learner, CPU s", per_weak_cpu, cvb_per_cpu, cvb_per_cpu / per_weak_cpu);
  std::printf("%-44s %12.5f %12.5f  (one plain pass over the codes) -> %.1fx\n", "one round on one thread, CPU s",
              round_cpu_1thread, pass_cpu, round_cpu_1thread / pass_cpu);
  if (bo.weak != fig_weak)
    std::printf("%-44s %12.4f %12s\n", ("T1 EER at " + std::to_string(fig_weak) + " weak").c_str(), ours_fig.eer,
                o.svm ? cv::format("%.4f", svm_m.eer).c_str() : "-");
  std::printf("%-44s %12.4f %12s  (linear SVM%s)\n", ("T1 EER, " + std::to_string(bo.weak) + " weak (aim < 0.10)").c_str(), ours.eer,
              o.svm ? cv::format("%.4f", svm_m.eer).c_str() : "-", o.svm ? cv::format(", %.1f s wall", svm_wall).c_str() : " skipped");
  std::printf("%-44s %12.4f %12.4f  (cv::ml::Boost REAL, %d stumps)\n", "T1 EER vs cv::ml::Boost", ours.eer, cvb_m.eer, o.cv_boost_weak);
  std::printf("%-44s %12.4f %12s\n", "T1 DR at 1% / 5% FPR", ours.dr_at_fpr_001, cv::format("%.4f", ours.dr_at_fpr_005).c_str());
  std::printf("%-44s %12.0f %12.0f  (HOG per window, cv::HOGDescriptor)\n", "windows/s, one core (target >= 100000)",
              windows_per_s, double(base_windows) / base_cpu);
  std::printf("%-44s %12.0f\n", "score_region/s through a HogImage pyramid", double(boxes.size()) / region_cpu);
  std::printf("%-44s %12.4f %12s  (%zu levels: %.4f s)\n", "precompute one 640x480 level, s", level_wall, "pyramid",
              pyramid.levels().size(), pyramid_wall);
  return 0;
}

CommandRegistrar reg{"bench-classifier", "Print the classifier figures beside their baselines (train time, EER, windows/s)",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<BenchOptions>();
                       sub.add_option("--daimler", o->daimler, "Daimler folder (default: ../shared/data/daimler, else synthetic)");
                       sub.add_option("--frames", o->frames, "Full frames for the scoring speed (default: ../shared/data/daimler-frames)");
                       sub.add_option("--threads", o->threads, "Threads for training (scoring is timed on one)")->check(CLI::NonNegativeNumber)->capture_default_str();
                       sub.add_option("--weak", o->weak, "Weak learners (default: config, 500)");
                       sub.add_option("--cv-boost-weak", o->cv_boost_weak, "Stumps for cv::ml::Boost (time per stump is what is compared)")
                           ->capture_default_str();
                       sub.add_option("--config", o->config, "YAML config (sections hog, boost)");
                       sub.add_option("--seed", o->seed, "Seed (synthetic data, random boxes)")->capture_default_str();
                       sub.add_flag("!--no-svm", o->svm, "Skip the linear SVM baseline");
                       sub.add_flag("--json", o->json, "Print one JSON object");
                       return [o] { return run_bench(*o); };
                     }};

}  // namespace
}  // namespace tagalong
