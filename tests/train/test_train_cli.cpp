// End-to-end: tagalong train / eval on the embedded synthetic set.
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "train/synthetic_daimler.hpp"
#include "vision/boosted_classifier.hpp"
#include "test_support.hpp"

using namespace tagalong;

using test::read_text;

TEST_CASE("tagalong train --compare and eval on the synthetic set: exit codes, JSON keys, files") {
  test::TempDir dir("train-cli");
  SyntheticDaimlerOptions so;
  so.positives_per_set = so.negatives_per_set = 60;
  const std::string data = write_synthetic_daimler(dir.file("daimler"), so);
  const std::string model = dir.file("m.h5");
  REQUIRE(test::run_tagalong("train --daimler " + data + " --sets 1,2 --weak 20 --threads 2 --out " + model +
                                 " --compare --test-sets T1 --json",
                             dir.file("train.json"), dir.file("train.err")) == 0);
  const auto j = nlohmann::json::parse(read_text(dir.file("train.json")));
  REQUIRE(j["methods"].size() == 3);
  std::vector<std::string> names;
  for (const auto& m : j["methods"]) {
    names.push_back(m["name"]);
    CHECK(m["train_seconds"].get<double>() > 0);
    for (const char* k : {"accuracy", "eer", "dr_at_fpr_0.01", "dr_at_fpr_0.05", "n"}) CHECK(m["test"]["T1"].contains(k));
    CHECK(m["test"]["T1"]["n"] == 120);
  }
  CHECK(names == std::vector<std::string>{"real_adaboost", "cv_boost_real", "linear_svm"});
  // The rendered figures are easy: our classifier must clearly beat chance.
  CHECK(j["methods"][0]["test"]["T1"]["eer"].get<double>() < 0.2);
  CHECK(std::filesystem::exists(dir.file("m-roc-T1.png")));

  const BoostedModel m = load_model(model, nullptr);
  CHECK(m.weak_count() == 20);
  CHECK(m.training_samples == 240);

  REQUIRE(test::run_tagalong("eval --model " + model + " --daimler " + data + " --sets T1 --json --roc " + dir.file("r"),
                             dir.file("eval.json")) == 0);
  const auto e = nlohmann::json::parse(read_text(dir.file("eval.json")));
  CHECK(e["n"] == 120);
  CHECK(e["eer"].get<double>() == doctest::Approx(j["methods"][0]["test"]["T1"]["eer"].get<double>()));
  CHECK(std::filesystem::exists(dir.file("r.csv")));
  CHECK(std::filesystem::exists(dir.file("r.png")));

  // Bad input: exit 2 with the cause naming the file / field.
  CHECK(test::run_tagalong("eval --model " + dir.file("none.h5") + " --daimler " + data) == 2);
  CHECK(test::run_tagalong("eval --model " + model + " --daimler " + data + " --sets T9", "", dir.file("e.err")) == 2);
  CHECK(read_text(dir.file("e.err")).find("T9") != std::string::npos);
  CHECK(test::run_tagalong("train --daimler " + data + " --weak 0 --out " + dir.file("x.h5")) == 2);
  CHECK(test::run_tagalong("train --daimler " + dir.file("nope") + " --out " + dir.file("x.h5")) == 2);
  CHECK(test::run_tagalong("train --bogus-flag") == 2);
}
