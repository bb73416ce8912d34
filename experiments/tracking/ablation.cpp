#include "experiments/tracking/ablation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <omp.h>
#include <opencv2/core.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "experiments/tracking/track_run.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong::ablation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double get(const json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

std::vector<std::string> list_logs(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "--logs", "not a folder");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".h5") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir, "--logs", "no .h5 logs in this folder");
  return out;
}


// The tracker options of one (log, subset) pair: one random stream per pair,
// whatever the thread count, keyed by the log's and the subset's names, so a
// pair's numbers do not change when the config lists other subsets.
track::RunOptions pair_options(const Options& o, const track::RunOptions& base, const std::string& log_file,
                               std::size_t subset_index) {
  track::RunOptions opt = base;
  opt.tracker.cues = o.subsets[subset_index];
  opt.match_radius_m = o.match_radius_m;
  opt.swap_min_frames = o.swap_min_frames;
  opt.tracker.seed = derive_seed(o.seed, name_key(log_file), name_key(opt.tracker.cues.name()));
  return opt;
}

// The result file of one pair: its metrics, or the error that stopped it.
json pair_result(const std::string& log_file, const tracking::CueSet& cues, const std::string& family,
                 const track::RunOutcome& r) {
  json j = {{"log", log_file}, {"cues", cues.name()}, {"family", family}};
  if (!r.metrics) {
    j["ok"] = false;
    j["error"] = r.error;
    return j;
  }
  const track::RunMetrics& m = *r.metrics;
  j["ok"] = true;
  j["frames"] = m.frames;
  j["table1"] = num(m.table1);
  j["table1_frames"] = m.table1_frames;
  j["mean_error_m"] = num(m.mean_error_m);
  j["p95_error_m"] = num(m.p95_error_m);
  j["within_0_3m"] = num(m.within);
  j["swaps"] = m.swaps;
  j["losses"] = m.losses;
  j["recoveries"] = m.recoveries;
  j["ms_per_frame"] = m.mean_times.total_ms();
  return j;
}

// Every unfinished subset of one log in one pass over the log (each frame read
// and decoded once); a log that cannot be read fails each of its pairs with
// the reason.
std::vector<json> run_log_subsets(const Options& o, const track::RunOptions& base, const std::string& log_file,
                                  const std::vector<std::size_t>& subsets) {
  std::vector<track::RunOptions> opts;
  for (std::size_t s : subsets) opts.push_back(pair_options(o, base, log_file, s));
  std::vector<track::RunOutcome> outcomes(subsets.size());
  std::string family = "unknown";
  try {
    const auto src = io::open_log_hdf5((fs::path(o.logs_dir) / log_file).string());
    if (auto it = src->info().attributes.find("family"); it != src->info().attributes.end()) family = it->second;
    outcomes = track::run_source_together(*src, opts);
  } catch (const std::exception& e) {
    for (auto& r : outcomes) r = {std::nullopt, e.what()};
  }
  std::vector<json> out;
  for (std::size_t k = 0; k < subsets.size(); ++k)
    out.push_back(pair_result(log_file, o.subsets[subsets[k]], family, outcomes[k]));
  return out;
}
}  // namespace

std::string result_path(const std::string& out_dir, const std::string& log_file, const tracking::CueSet& cues) {
  std::string c = cues.name();
  std::replace(c.begin(), c.end(), '+', '_');
  return (fs::path(out_dir) / "results" / (fs::path(log_file).stem().string() + "__" + c + ".json")).string();
}

std::string default_config() {
  const fs::path p = fs::path(TAGALONG_SOURCE_DIR_FOR_DATA) / "configs" / "ablation.yaml";
  return fs::exists(p) ? p.string() : std::string();
}

Options options_from_config(const std::string& path, Options o) {
  o.config = path;
  if (path.empty()) return o;
  const ConfigReader root = ConfigReader::load(path);
  const ConfigReader a = root.child("ablation");
  a.allow_only({"subsets", "seed", "match_radius_m", "swap_min_frames"});
  a.get("seed", o.seed);
  a.get("match_radius_m", o.match_radius_m);
  if (!(o.match_radius_m > 0)) a.fail("match_radius_m", "must be positive");
  a.get("swap_min_frames", o.swap_min_frames);
  if (o.swap_min_frames < 1) a.fail("swap_min_frames", "must be >= 1");
  if (a.has("subsets")) {
    std::vector<std::string> names;
    a.get("subsets", names);
    if (names.empty()) a.fail("subsets", "needs at least one cue subset");
    o.subsets.clear();
    for (const auto& n : names) o.subsets.push_back(tracking::CueSet::parse(n, path, "ablation.subsets"));
  }
  return o;
}

BatchStats run_batch(const Options& o) {
  const auto logs = list_logs(o.logs_dir);
  track::RunOptions base;
  {
    const ConfigReader root = o.config.empty() ? ConfigReader::empty() : ConfigReader::load(o.config);
    base.tracker = tracking::TrackerOptions::from_yaml(root);
    if (o.config.empty()) base.tracker.eval_scope = "all";  // as configs/ablation.yaml
  }
  if (!o.model.empty()) base.model = std::make_shared<const BoostedModel>(load_model(o.model));
  fs::create_directories(fs::path(o.out_dir) / "results");
  // Work items are logs, each with its unfinished subsets, run together in
  // one pass: a log is read and its frames decoded once, not once per subset
  // (reading holds HDF5's global lock, and PNG decoding was ~45 % of the CPU
  // with one decode per subset). Longest logs first (by file size) so that the last items are
  // short and both threads finish together.
  struct Item {
    std::size_t log;
    std::uintmax_t bytes;
    std::vector<std::size_t> subsets;
  };
  std::vector<Item> todo;
  BatchStats st;
  std::size_t pairs_todo = 0;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    Item it{l, 0, {}};
    for (std::size_t s = 0; s < o.subsets.size(); ++s) {
      ++st.pairs;
      if (fs::exists(result_path(o.out_dir, logs[l], o.subsets[s]))) {
        ++st.skipped;
        continue;
      }
      it.subsets.push_back(s);
    }
    if (it.subsets.empty()) continue;
    std::error_code ec;
    it.bytes = fs::file_size(fs::path(o.logs_dir) / logs[l], ec);
    pairs_todo += it.subsets.size();
    todo.push_back(std::move(it));
  }
  std::stable_sort(todo.begin(), todo.end(), [](const Item& a, const Item& b) { return a.bytes > b.bytes; });
  // Each worker runs one log on one core; OpenCV's own threads would only
  // compete with the other workers.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  Progress progress("ablate", pairs_todo);
  std::size_t done = 0, failed = 0;
  std::mutex mu;
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, o.threads))
  for (long k = 0; k < long(todo.size()); ++k) {
    const Item& item = todo[std::size_t(k)];
    const std::vector<json> results = run_log_subsets(o, base, logs[item.log], item.subsets);
    for (std::size_t i = 0; i < item.subsets.size(); ++i) {
      const json& r = results[i];
      try {
        write_file_atomically(result_path(o.out_dir, logs[item.log], o.subsets[item.subsets[i]]), r.dump(1) + "\n");
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        std::cerr << "ablate: " << e.what() << "\n";
      }
      progress.tick();
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (!r.value("ok", false)) ++failed;
      if (o.stop_after > 0 && done >= o.stop_after) std::_Exit(137);  // as if killed
    }
  }
  progress.finish();
  cv::setNumThreads(cv_threads);
  st.run = done;
  st.failed = failed;
  return st;
}

std::pair<double, double> mean_ci95(const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n < 2) return {NAN, NAN};
  double m = 0;
  for (double x : v) m += x;
  m /= double(n);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  const double sd = std::sqrt(ss / double(n - 1));
  // Two-sided 97.5 % quantiles of Student's t for 1..30 degrees of freedom, then the normal.
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  const double q = n - 1 <= 30 ? t[n - 2] : 1.96;
  const double h = q * sd / std::sqrt(double(n));
  return {m - h, m + h};
}

namespace {
struct Agg {
  int logs = 0, failed = 0, swaps = 0, losses = 0, recoveries = 0;
  std::vector<double> table1, mean_err, p95, within;
  void add(const json& r) {
    if (!r.value("ok", false)) {
      ++failed;
      return;
    }
    ++logs;
    auto push = [](std::vector<double>& v, double x) {
      if (std::isfinite(x)) v.push_back(x);
    };
    push(table1, get(r, "table1"));
    push(mean_err, get(r, "mean_error_m"));
    push(p95, get(r, "p95_error_m"));
    push(within, get(r, "within_0_3m"));
    swaps += r.value("swaps", 0);
    losses += r.value("losses", 0);
    recoveries += r.value("recoveries", 0);
  }
};
double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}
std::string f3(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string ci(const std::vector<double>& v) {
  const auto c = mean_ci95(v);
  return std::isfinite(c.first) ? "[" + f3(c.first) + ", " + f3(c.second) + "]" : "-";
}
std::string csv_ci(const std::vector<double>& v) {
  const auto c = mean_ci95(v);
  return f3(c.first) + "," + f3(c.second);
}
}  // namespace

json merge(const Options& o, std::string* markdown) {
  const fs::path dir = fs::path(o.out_dir) / "results";
  std::map<std::string, Agg> by_subset;
  std::map<std::pair<std::string, std::string>, Agg> by_family;
  std::vector<std::string> errors;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".json") continue;  // *.json.tmp of a killed run
      json r;
      try {
        std::ifstream f(e.path());
        r = json::parse(f);
      } catch (const std::exception& ex) {
        errors.push_back(e.path().filename().string() + ": unreadable (" + ex.what() + ")");
        continue;
      }
      const std::string cues = r.value("cues", "?");
      by_subset[cues].add(r);
      by_family[{r.value("family", "unknown"), cues}].add(r);
      if (!r.value("ok", false)) errors.push_back(r.value("log", "?") + " [" + cues + "]: " + r.value("error", "?"));
    }
  json out = {{"subsets", json::array()}};
  std::ostringstream csv, md, fam;
  csv << "cues,logs,failed,table1,table1_ci_lo,table1_ci_hi,mean_error_m,mean_error_ci_lo,mean_error_ci_hi,p95_error_m,"
         "p95_error_ci_lo,p95_error_ci_hi,within_0_3m,within_ci_lo,within_ci_hi,swaps,losses,recoveries\n";
  md << "| cues | logs | failed | Table 1 [95% CI] | mean error m [CI] | p95 error m [CI] | within 0.3 m [CI] | swaps | "
        "losses | recoveries |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& cs : o.subsets) {
    const std::string name = cs.name();
    const Agg a = by_subset.count(name) ? by_subset[name] : Agg{};
    const auto c = mean_ci95(a.table1);
    out["subsets"].push_back({{"cues", name}, {"logs", a.logs}, {"failed", a.failed}, {"table1", num(mean(a.table1))},
                              {"table1_ci", {num(c.first), num(c.second)}}, {"mean_error_m", num(mean(a.mean_err))},
                              {"p95_error_m", num(mean(a.p95))}, {"within_0_3m", num(mean(a.within))},
                              {"swaps", a.swaps}, {"losses", a.losses}, {"recoveries", a.recoveries}});
    csv << name << ',' << a.logs << ',' << a.failed << ',' << f3(mean(a.table1)) << ',' << csv_ci(a.table1) << ','
        << f3(mean(a.mean_err)) << ',' << csv_ci(a.mean_err) << ',' << f3(mean(a.p95)) << ',' << csv_ci(a.p95) << ','
        << f3(mean(a.within)) << ',' << csv_ci(a.within) << ',' << a.swaps << ',' << a.losses << ',' << a.recoveries
        << '\n';
    md << "| " << name << " | " << a.logs << " | " << a.failed << " | " << f3(mean(a.table1)) << ' ' << ci(a.table1)
       << " | " << f3(mean(a.mean_err)) << ' ' << ci(a.mean_err) << " | " << f3(mean(a.p95)) << ' ' << ci(a.p95)
       << " | " << f3(mean(a.within)) << ' ' << ci(a.within) << " | " << a.swaps << " | " << a.losses << " | "
       << a.recoveries << " |\n";
  }
  fam << "family,cues,logs,failed,table1,mean_error_m,p95_error_m,within_0_3m,swaps,losses,recoveries\n";
  md << "\nPer scenario family (info.attributes[\"family\"] of each log):\n\n"
     << "| family | cues | logs | Table 1 | mean error m | within 0.3 m | swaps | losses | recoveries |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, a] : by_family) {
    fam << key.first << ',' << key.second << ',' << a.logs << ',' << a.failed << ',' << f3(mean(a.table1)) << ','
        << f3(mean(a.mean_err)) << ',' << f3(mean(a.p95)) << ',' << f3(mean(a.within)) << ',' << a.swaps << ','
        << a.losses << ',' << a.recoveries << '\n';
    md << "| " << key.first << " | " << key.second << " | " << a.logs << " | " << f3(mean(a.table1)) << " | "
       << f3(mean(a.mean_err)) << " | " << f3(mean(a.within)) << " | " << a.swaps << " | " << a.losses << " | "
       << a.recoveries << " |\n";
  }
  if (!errors.empty()) {
    md << "\nFailed pairs:\n\n";
    for (const auto& e : errors) md << "- " << e << "\n";
  }
  fs::create_directories(o.out_dir);
  write_file_atomically((fs::path(o.out_dir) / "ablation.csv").string(), csv.str());
  write_file_atomically((fs::path(o.out_dir) / "by_family.csv").string(), fam.str());
  write_file_atomically((fs::path(o.out_dir) / "ablation.md").string(), md.str());
  write_file_atomically((fs::path(o.out_dir) / "ablation.json").string(), out.dump(2) + "\n");
  if (markdown) *markdown = md.str();
  return out;
}

}  // namespace tagalong::ablation
