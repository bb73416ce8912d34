#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "experiments/tracking/ablation.hpp"
#include "experiments/tracking/synthetic_scene.hpp"
#include "io/log_hdf5.hpp"
#include "test_support.hpp"

using namespace tagalong;
using nlohmann::json;

namespace {
void make_logs(const test::TempDir& d) {
  test::fs::create_directories(d.path / "logs");
  for (int k = 0; k < 3; ++k) {
    synth::SceneOptions s;
    s.scans = 12;
    s.seed = std::uint64_t(k + 1);
    synth::Person t;
    t.start_m = {1.6 + 0.2 * k, -0.2};
    t.vel_mps = {0.4, 0.05 * k};
    synth::Person o;
    o.id = 1;
    o.start_m = {2.4, 0.8};
    o.shirt_bgr = {200, 140, 30};
    s.people = {t, o};
    Log log = synth::make_log(s);
    log.info.attributes["family"] = k < 2 ? "walk" : "other";
    io::write_log_hdf5(log, (d.path / "logs" / ("log" + std::to_string(k) + ".h5")).string());
  }
  std::ofstream(d.path / "logs" / "broken.h5") << "not an hdf5 file";
  std::ofstream(d.file("abl.yaml")) << "base: " << TAGALONG_SOURCE_DIR << "/configs/ablation.yaml\n"
                                    << "ablation: {subsets: [L, C, L+C]}\n";
}

std::map<std::string, json> results(const std::string& out) {
  std::map<std::string, json> m;
  for (const auto& e : test::fs::directory_iterator(out + "/results")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream f(e.path());
    json j = json::parse(f);
    j.erase("ms_per_frame");  // timing differs run to run
    m[e.path().filename().string()] = j;
  }
  return m;
}
}  // namespace

TEST_CASE("95% confidence interval of a mean (Student t)") {
  const auto c = ablation::mean_ci95({1, 2, 3});
  // mean 2, sd 1, t(0.975, 2) = 4.303: half-width 4.303 / sqrt 3.
  CHECK(c.first == doctest::Approx(2 - 4.303 / std::sqrt(3.0)));
  CHECK(c.second == doctest::Approx(2 + 4.303 / std::sqrt(3.0)));
  CHECK(std::isnan(ablation::mean_ci95({1}).first));
}

TEST_CASE("Ablation batch: resumes after a killed run without redoing pairs; same results on 1 and 2 threads") {
  test::TempDir d("ablate");
  make_logs(d);
  const std::string common = " --logs " + d.file("logs") + " --config " + d.file("abl.yaml");
  const std::string out = d.file("out");
  // A run killed after 4 of the 12 pairs (4 logs x 3 subsets), plus a stale
  // temporary file as a kill mid-write leaves.
  CHECK(test::run_tagalong("ablate" + common + " --out " + out + " --threads 1 --stop-after 4") == 137);
  auto first = results(out);
  REQUIRE(first.size() == 4);
  std::map<std::string, test::fs::file_time_type> stamp;
  for (const auto& [name, j] : first) stamp[name] = test::fs::last_write_time(out + "/results/" + name);
  std::ofstream(out + "/results/log2__L_C.json.tmp") << "{half";

  CHECK(test::run_tagalong("ablate" + common + " --out " + out + " --threads 2 --json", d.file("j.json"),
                           d.file("err.txt")) == 0);
  const auto all = results(out);
  CHECK(all.size() == 12);
  for (const auto& [name, t] : stamp) CHECK(test::fs::last_write_time(out + "/results/" + name) == t);
  std::ifstream err(d.file("err.txt"));
  const std::string err_text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  CHECK(err_text.find("8 run, 4 already done") != std::string::npos);

  std::ifstream jf(d.file("j.json"));
  const json j = json::parse(jf);
  REQUIRE(j["subsets"].size() == 3);
  for (const auto& s : j["subsets"]) {
    CHECK(s["logs"] == 3);
    CHECK(s["failed"] == 1);  // broken.h5, recorded with its error
    CHECK(s["table1_ci"].size() == 2);
    for (const char* k : {"table1", "mean_error_m", "p95_error_m", "within_0_3m", "swaps", "losses", "recoveries"})
      CHECK(s.contains(k));
  }
  CHECK(j["subsets"][2]["cues"] == "L+C");
  CHECK(j["subsets"][2]["mean_error_m"].get<double>() < 0.3);
  CHECK(all.at("broken__L.json")["ok"] == false);
  CHECK(all.at("broken__L.json")["error"].get<std::string>().find("broken.h5") != std::string::npos);
  for (const char* f : {"/ablation.csv", "/ablation.md", "/by_family.csv"}) CHECK(test::fs::file_size(out + f) > 50);

  // A fresh single-thread run gives the same results as the killed-and-resumed
  // run that mixed 1 and 2 threads.
  const std::string out1 = d.file("out1");
  CHECK(test::run_tagalong("ablate" + common + " --out " + out1 + " --threads 1") == 0);
  const auto one = results(out1);
  REQUIRE(one.size() == all.size());
  for (const auto& [name, r] : all) CHECK(one.at(name) == r);
}

TEST_CASE("Ablation batch: a pair's results do not depend on which other subsets the config lists") {
  test::TempDir d("ablate-order");
  make_logs(d);
  std::ofstream(d.file("two.yaml")) << "base: " << TAGALONG_SOURCE_DIR << "/configs/ablation.yaml\n"
                                    << "ablation: {subsets: [L+C, C]}\n";
  const std::string logs = " --logs " + d.file("logs") + " --threads 1";
  REQUIRE(test::run_tagalong("ablate" + logs + " --config " + d.file("abl.yaml") + " --out " + d.file("a")) == 0);
  REQUIRE(test::run_tagalong("ablate" + logs + " --config " + d.file("two.yaml") + " --out " + d.file("b")) == 0);
  const auto a = results(d.file("a")), b = results(d.file("b"));
  REQUIRE(b.size() == 8);  // 4 logs x 2 subsets
  for (const auto& [name, r] : b) CHECK(a.at(name) == r);
}

TEST_CASE("ablate without --config, run from another folder, takes the source tree's configs/ablation.yaml") {
  test::TempDir d("ablate-default");
  make_logs(d);
  // From the temporary folder, where no configs/ablation.yaml lies below the working directory.
  const std::string cmd = "cd " + d.path.string() + " && " + test::tagalong_bin() + " ablate --logs logs --out out " +
                          "--threads 1 --json > j.json 2> e.txt";
  const int st = std::system(cmd.c_str());
  CAPTURE(test::read_text(d.file("e.txt")));
  REQUIRE(WIFEXITED(st));
  REQUIRE(WEXITSTATUS(st) == 0);
  const json j = json::parse(test::read_text(d.file("j.json")));
  // configs/ablation.yaml's seven subsets, each scored (those with H fail without --model).
  REQUIRE(j["subsets"].size() == 7);
  for (const auto& s : j["subsets"])
    if (s["cues"].get<std::string>().find('H') == std::string::npos) CHECK(s["table1"].is_number());
}
