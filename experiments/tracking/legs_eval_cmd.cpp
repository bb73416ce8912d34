// `tagalong legs-eval --bags DIR`: the leg templates as a leg detector on the
// labelled leg_tracker bags, beside a segment-based baseline.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "experiments/tracking/legs_eval.hpp"
#include "io/log_reader.hpp"
#include "laser/leg_detector.hpp"

namespace tagalong {
namespace {

struct LegsCmd {
  std::string bags, config;
  double radius = 0.15;
  bool json = false;
};

int run_legs(const LegsCmd& c) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(c.bags)) throw InputError(c.bags, "--bags", "not a folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(c.bags))
    if (e.path().extension() == ".bag") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(c.bags, "--bags", "no .bag files");
  const ConfigReader root = c.config.empty() ? ConfigReader::empty() : ConfigReader::load(c.config);
  const laser::LaserOptions lopt = laser::LaserOptions::from_yaml(root.child("laser"));
  std::vector<std::vector<legs::Scored>> tdet, bdet;
  std::vector<std::vector<Eigen::Vector2d>> labels;
  legs::PointScores points;  // L at every representative point, on legs and off them
  for (const auto& f : files) {
    const Log log = io::read_log(f);
    if (log.legs.empty()) throw InputError(f, "legs", "no leg labels in this bag");
    std::map<double, std::size_t> by_stamp;
    for (std::size_t i = 0; i < log.scans.size(); ++i) by_stamp[log.scans[i].stamp_s] = i;
    std::unique_ptr<laser::LegTemplateMatcher> m;
    for (const auto& lab : log.legs) {
      // The labelled scan: same stamp (to 1 ms).
      auto it = by_stamp.lower_bound(lab.stamp_s - 1e-3);
      if (it == by_stamp.end() || std::abs(it->first - lab.stamp_s) > 1e-3) continue;
      const LaserScan& s = log.scans[it->second];
      if (!m || m->angle_increment_rad() != std::abs(double(s.angle_increment_rad)))
        m = std::make_unique<laser::LegTemplateMatcher>(lopt, s.angle_increment_rad, std::max(1.0, double(s.range_max_m)));
      std::vector<legs::Scored> t;
      for (const auto& d : laser::detect_legs(s, *m)) t.push_back({d.xy_m, d.score});
      tdet.push_back(std::move(t));
      bdet.push_back(legs::baseline_legs(s));
      legs::add_point_scores(s, lab.legs_m, *m, points);
      labels.push_back(lab.legs_m);
    }
  }
  const auto t = legs::evaluate("templates", tdet, labels, c.radius);
  const auto b = legs::evaluate("baseline", bdet, labels, c.radius);
  const double point_auc = legs::auc(points.on_leg, points.off_leg);
  if (c.json) {
    nlohmann::json j = {{"methods", nlohmann::json::array()}};
    for (const auto& r : {t, b})
      j["methods"].push_back({{"name", r.name}, {"scans", r.scans}, {"precision", r.precision}, {"recall", r.recall}, {"ap", r.ap}});
    j["methods"][0]["point_auc"] = point_auc;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "leg detection on " << files.size() << " bags, " << t.scans << " labelled scans, " << t.labels
              << " labelled legs (match within " << c.radius << " m; precision/recall at the best-F1 threshold)\n"
              << "| method | precision | recall | AP | detections |\n|---|---|---|---|---|\n";
    for (const auto& r : {t, b})
      std::cout << "| " << r.name << " | " << r.precision << " | " << r.recall << " | " << r.ap << " | " << r.detections
                << " |\n";
    std::cout << "L (Eq. 5-7) per representative point within 8 m: AUC " << point_auc << " between the "
              << points.on_leg.size() << " points within 0.08 m of a labelled leg and the " << points.off_leg.size()
              << " farther than 0.3 m from every leg (0.5 = chance)\n";
  }
  return 0;
}

CommandRegistrar reg{"legs-eval", "Score the leg templates as a leg detector on labelled bags, beside a baseline",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<LegsCmd>();
                       sub.add_option("--bags", c->bags, "Folder of labelled ROS1 bags (../shared/data/legs/labelled)")->required();
                       sub.add_option("--config", c->config, "Config with section laser (default: the paper's)");
                       sub.add_option("--match-radius", c->radius, "Match radius (m)")->capture_default_str();
                       sub.add_flag("--json", c->json, "Print JSON");
                       return [c] { return run_legs(*c); };
                     }};

}  // namespace
}  // namespace tagalong
