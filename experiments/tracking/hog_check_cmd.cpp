// `tagalong hog-check --logs DIR --model M`: does the H cue separate people
// from the rest on simulated logs? Per log and overall, the ROC AUC of H at
// the target's truth box (the simulator's own picture box), at the box the
// tracker projects for the target's true floor position (camera model and
// mount, as the tracker scores it), and at the boxes of representative points
// away from every person, against each other. Truth box good but projected
// box bad means the projection is off; both bad means the classifier does
// not see the rendered people as pedestrians.
// It also checks what each scenario family's distractors do to the colour
// cue C: per frame, the highest C over the boxes of the target's own
// representative points, of other people's points and of points away from
// every person (where a static object of the target's colour lies), and the
// share of frames in which the target's beats each (a distractor that fools
// colour drives that share down).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/tracking/legs_eval.hpp"
#include "experiments/tracking/track_run.hpp"
#include "io/log_reader.hpp"
#include "laser/representative_points.hpp"
#include "tracking/hog_cue.hpp"
#include "tracking/person_region.hpp"
#include "tracking/region_scorer.hpp"
#include "vision/color_histogram.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

struct HogCheckCmd {
  std::string logs, model, config;
  int every = 5;             // every k-th frame
  double min_visible = 0.9;  // truth boxes at least this unoccluded
  double clear_m = 0.7;      // "non-person" points: this far from every person
  double target_m = 0.3;     // the target's points: this near its true position
  bool json = false;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / double(v.size());
}

struct Scores {
  std::vector<double> truth, projected, target_points, others, background;
  // Colour: per frame, the highest C at the target's points and at the other
  // group's points (frames where both groups have a box).
  std::vector<double> c_target_vs_people, c_people, c_target_vs_background, c_background;
  void append(const Scores& o) {
    for (auto [d, s] : {std::pair{&truth, &o.truth}, {&projected, &o.projected}, {&target_points, &o.target_points},
                        {&others, &o.others}, {&background, &o.background},
                        {&c_target_vs_people, &o.c_target_vs_people}, {&c_people, &o.c_people},
                        {&c_target_vs_background, &o.c_target_vs_background}, {&c_background, &o.c_background}})
      d->insert(d->end(), s->begin(), s->end());
  }
};

// Share of pairs with a[i] > b[i] (ties count half).
double wins(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty()) return NAN;
  double w = 0;
  for (std::size_t i = 0; i < a.size(); ++i) w += a[i] > b[i] ? 1.0 : a[i] == b[i] ? 0.5 : 0.0;
  return w / double(a.size());
}

nlohmann::json row(const std::string& name, const Scores& s) {
  auto j = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"log", name},
          {"frames_with_truth_box", s.truth.size()},
          {"background_boxes", s.background.size()},
          {"auc_truth_box", j(legs::auc(s.truth, s.background))},
          {"auc_projected_box", j(legs::auc(s.projected, s.background))},
          {"auc_target_points", j(legs::auc(s.target_points, s.background))},
          {"auc_other_people", j(legs::auc(s.others, s.background))},
          {"mean_h_truth", j(mean(s.truth))},
          {"mean_h_projected", j(mean(s.projected))},
          {"mean_h_target_points", j(mean(s.target_points))},
          {"mean_h_background", j(mean(s.background))},
          {"colour_frames_with_people", s.c_people.size()},
          {"mean_c_target", j(mean(s.c_target_vs_people.empty() ? s.c_target_vs_background : s.c_target_vs_people))},
          {"mean_c_other_people", j(mean(s.c_people))},
          {"mean_c_background", j(mean(s.c_background))},
          {"c_target_beats_people", j(wins(s.c_target_vs_people, s.c_people))},
          {"c_target_beats_background", j(wins(s.c_target_vs_background, s.c_background))}};
}

Scores check_log(const std::string& path, const track::RunOptions& ro, const HogCheckCmd& c) {
  auto src = io::open_log(path);
  const auto cam = src->camera();
  if (!cam) throw InputError(path, "camera", "the log has no camera model");
  tracking::HogRegionScorer scorer(ro.model, tracking::parse_hog_path(ro.tracker.hog_path), 40, 480);
  const tracking::TrackerOptions& to = ro.tracker;
  // The person box of a floor point, as the tracker takes it.
  auto person_box = [&](const Eigen::Vector2d& p) { return tracking::person_region(*cam, p, to.region); };
  Scores s;
  LogFrame f;
  // The target's colour model, as the tracker takes it: every pixel of the
  // region at its true position in the first frame with a picture.
  vision::HsHistogram model;
  while (src->next(f)) {
    if (!f.image || !f.truth || !f.truth->target) continue;
    if (model.empty() || f.index % std::size_t(c.every) != 0) {
      if (!model.empty()) continue;
      const cv::Mat first = cv::imdecode(f.image->data, cv::IMREAD_COLOR);
      if (const auto r = first.empty() ? std::nullopt : person_box({f.truth->target->x_m, f.truth->target->y_m}))
        model = vision::hs_histogram_sampled(first, *r, 0);
      if (f.index % std::size_t(c.every) != 0) continue;
    }
    const cv::Mat img = cv::imdecode(f.image->data, cv::IMREAD_COLOR);
    if (img.empty()) throw InputError(path, "image", "cannot decode frame " + std::to_string(f.index));
    const PersonState& t = *f.truth->target;
    // Colour per point group: the highest C of the frame's boxes in it.
    double c_t = NAN, c_p = NAN, c_b = NAN;
    auto colour = [&](const cv::Rect& r, double& best) {
      if (model.empty()) return;
      const cv::Rect b = tracking::snap_box(r, to.hog_snap, double(r.width) / double(r.height));
      const vision::HsHistogram h = vision::hs_histogram_sampled(img, b, to.color_samples);
      if (h.empty()) return;
      const double v = vision::bhattacharyya(model, h);
      if (!(best >= v)) best = v;
    };
    std::vector<std::optional<cv::Rect>> boxes;
    std::vector<std::vector<double>*> into;
    auto truth_box = [&](const PersonState& p) {
      return cv::Rect(int(std::lround(p.box_x_px)), int(std::lround(p.box_y_px)), int(std::lround(p.box_w_px)),
                      int(std::lround(p.box_h_px)));
    };
    if (t.box_w_px > 0 && t.box_h_px >= to.region.min_height_px && t.visible_fraction >= c.min_visible)
      if (const auto pb = person_box({t.x_m, t.y_m})) {
        boxes.push_back(truth_box(t));
        into.push_back(&s.truth);
        boxes.push_back(pb);
        into.push_back(&s.projected);
      }
    for (const auto& o : f.truth->others)
      if (o.box_w_px > 0 && o.box_h_px >= to.region.min_height_px && o.visible_fraction >= c.min_visible) {
        boxes.push_back(truth_box(o));
        into.push_back(&s.others);
      }
    std::vector<Eigen::Vector2d> xy;
    for (const auto& rp : laser::representative_points(f.scan, to.laser)) xy.push_back(f.scan.mount * rp.xy_m);
    const auto centre = tracking::local_centroids(xy, to.region_centre_radius_m);
    for (std::size_t k = 0; k < xy.size(); ++k) {
      const Eigen::Vector2d& p = xy[k];
      const double to_target = (p - Eigen::Vector2d(t.x_m, t.y_m)).norm();
      if (to_target <= c.target_m) {
        const auto b = person_box(centre[k]);
        if (b) colour(*b, c_t);
        if (b && !into.empty() && into.front() == &s.truth) {
          boxes.push_back(b);
          into.push_back(&s.target_points);
        }
        continue;
      }
      bool clear = to_target > c.clear_m, on_other = false;
      for (const auto& o : f.truth->others) {
        const double d = (p - Eigen::Vector2d(o.x_m, o.y_m)).norm();
        clear = clear && d > c.clear_m;
        on_other = on_other || d <= c.target_m;
      }
      if (on_other)
        if (const auto b = person_box(centre[k])) colour(*b, c_p);
      if (!clear) continue;
      if (const auto b = person_box(centre[k])) {
        colour(*b, c_b);
        boxes.push_back(b);
        into.push_back(&s.background);
      }
    }
    if (std::isfinite(c_t) && std::isfinite(c_p)) {
      s.c_target_vs_people.push_back(c_t);
      s.c_people.push_back(c_p);
    }
    if (std::isfinite(c_t) && std::isfinite(c_b)) {
      s.c_target_vs_background.push_back(c_t);
      s.c_background.push_back(c_b);
    }
    const auto h = tracking::hog_cue(scorer, img, boxes, to);
    for (std::size_t i = 0; i < h.size(); ++i) into[i]->push_back(h[i]);
  }
  return s;
}

int run_hog_check(const HogCheckCmd& c) {
  if (!fs::is_directory(c.logs)) throw InputError(c.logs, "--logs", "not a folder");
  if (c.every < 1) throw InputError("", "--every", "must be >= 1");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(c.logs))
    if (e.path().extension() == ".h5") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(c.logs, "--logs", "no .h5 logs");
  const track::RunOptions ro = track::load_run_options(c.config, c.model);
  if (!ro.model) throw InputError("", "--model", "a classifier model is needed");
  nlohmann::json out = {{"logs", nlohmann::json::array()}};
  Scores all;
  if (!c.json)
    std::printf("H (HOG cue) ROC AUC against boxes of representative points > %.1f m from every person;\n"
              "C (colour cue): mean of the per-frame highest C at the target's points / other people's points / "
              "background points, and the share of frames where the target's beats the people's / the background's\n"
              "| log | frames | truth box | projected box | target's points | other people | mean H truth / projected / "
              "target's points / background | C target / people / background | C target beats people / background |\n"
              "|---|---|---|---|---|---|---|---|---|\n",
              c.clear_m);
  auto print = [&c](const nlohmann::json& r) {
    if (c.json) return;
    auto f = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.2f / %.2f / %.2f / %.2f | %.3f / %.3f / %.3f | %.3f / %.3f |\n",
                r["log"].get<std::string>().c_str(), r["frames_with_truth_box"].get<std::size_t>(), f(r["auc_truth_box"]),
                f(r["auc_projected_box"]), f(r["auc_target_points"]), f(r["auc_other_people"]), f(r["mean_h_truth"]),
                f(r["mean_h_projected"]), f(r["mean_h_target_points"]), f(r["mean_h_background"]), f(r["mean_c_target"]),
                f(r["mean_c_other_people"]), f(r["mean_c_background"]), f(r["c_target_beats_people"]),
                f(r["c_target_beats_background"]));
  };
  for (const auto& f : files) {
    const Scores s = check_log(f, ro, c);
    all.append(s);
    out["logs"].push_back(row(fs::path(f).filename().string(), s));
    print(out["logs"].back());
  }
  out["all"] = row("all", all);
  print(out["all"]);
  if (c.json) std::cout << out.dump(2) << "\n";
  return 0;
}

CommandRegistrar reg{"hog-check",
                     "Does the HOG cue separate the simulated people from the background (ROC AUC per log), and do the "
                     "distractors fool the colour cue?",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<HogCheckCmd>();
                       sub.add_option("--logs", c->logs, "Folder of simulated logs (*.h5, with truth boxes)")->required();
                       sub.add_option("--model", c->model, "Boosted HOG classifier")->required();
                       sub.add_option("--config", c->config, "Tracker config (person size, hog_box_scale, hog_snap)");
                       sub.add_option("--every", c->every, "Use every k-th frame")->capture_default_str();
                       sub.add_option("--min-visible", c->min_visible, "Truth boxes at least this unoccluded")
                           ->capture_default_str();
                       sub.add_option("--clear", c->clear_m, "Background points: at least this far (m) from every person")
                           ->capture_default_str();
                       sub.add_option("--target", c->target_m, "Target's points: within this (m) of its true position")
                           ->capture_default_str();
                       sub.add_flag("--json", c->json, "Print JSON instead of the table");
                       return [c] { return run_hog_check(*c); };
                     }};

}  // namespace
}  // namespace tagalong
