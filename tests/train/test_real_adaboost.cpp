#include <cmath>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "train/real_adaboost.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

// A HOG layout whose descriptor has exactly `dims` dimensions is not needed
// for boosting itself; the trainer checks only that sizes agree, so the toy
// sets use a tiny 1-block layout: 2x2 window, one 2x2 block of one cell, bins = dims.
HogParams toy_hog(int dims) {
  HogParams p;
  p.window = p.block = p.block_stride = p.cell = {2, 2};
  p.bins = dims;
  return p;
}

QuantisedFeatures toy_codes(const std::vector<std::vector<int>>& codes_by_dim, int bins) {
  QuantisedFeatures q;
  q.dims = int(codes_by_dim.size());
  q.samples = int(codes_by_dim[0].size());
  q.bins = bins;
  q.lo.assign(std::size_t(q.dims), 0.f);
  q.inv_width.assign(std::size_t(q.dims), 1.f);  // value v -> bin floor(v)
  for (const auto& d : codes_by_dim)
    for (int c : d) q.codes.push_back(std::uint8_t(c));
  return q;
}

}  // namespace

TEST_CASE("one Real AdaBoost round matches hand-computed bin weights, Z and outputs") {
  // 4 positives, 4 negatives, 2 dimensions, 2 bins. Balanced initial weights
  // are 1/8 each. Dimension 0 codes: pos 0,0,0,1  neg 1,1,1,0
  //   W+ = (3/8, 1/8), W- = (1/8, 3/8): Z = 2 (sqrt(3/64) + sqrt(3/64)) = sqrt(3)/2 = 0.866
  // Dimension 1 codes: pos 0,1,0,1  neg 0,1,0,1: Z = 2 (1/4 + 1/4) = 1 (useless)
  const std::vector<std::int8_t> y = {1, 1, 1, 1, -1, -1, -1, -1};
  const QuantisedFeatures q = toy_codes({{0, 0, 0, 1, 1, 1, 1, 0}, {0, 1, 0, 1, 0, 1, 0, 1}}, 2);
  BoostOptions o;
  o.weak = 1;
  o.bins = 2;
  o.eps = 1e-3;
  const BoostResult r = train_real_adaboost(q, y, toy_hog(2), o);
  REQUIRE(r.model.weak_count() == 1);
  CHECK(r.model.feature[0] == 0);
  CHECK(r.rounds[0].z == doctest::Approx(std::sqrt(3.0) / 2).epsilon(1e-6));
  CHECK(r.model.outputs[0] == doctest::Approx(0.5 * std::log((3.0 / 8 + 1e-3) / (1.0 / 8 + 1e-3))).epsilon(1e-6));
  CHECK(r.model.outputs[1] == doctest::Approx(0.5 * std::log((1.0 / 8 + 1e-3) / (3.0 / 8 + 1e-3))).epsilon(1e-6));
  CHECK(r.rounds[0].train_error == doctest::Approx(2.0 / 8));  // one positive and one negative in the wrong bin
}

TEST_CASE("the second round uses the reweighted samples") {
  // After round 1 on dimension 0 above, the two misclassified samples carry
  // weight exp(h) each, relative to exp(-h) for the others: with h = 1/2 ln 3
  // (eps -> 0) that is sqrt(3) vs 1/sqrt(3), i.e. 3:1. A dimension that
  // separates exactly the two hard samples wins round 2.
  const std::vector<std::int8_t> y = {1, 1, 1, 1, -1, -1, -1, -1};
  const QuantisedFeatures q =
      toy_codes({{0, 0, 0, 1, 1, 1, 1, 0}, {0, 1, 0, 1, 0, 1, 0, 1}, {0, 0, 0, 1, 1, 1, 1, 1}}, 2);
  BoostOptions o;
  o.weak = 2;
  o.bins = 2;
  o.eps = 1e-9;
  const BoostResult r = train_real_adaboost(q, y, toy_hog(3), o);
  // Round 1: dimension 2 has W+ = (3/8, 1/8), W- = (0, 4/8): Z = 2 sqrt(1/8 * 4/8) = 0.5 < 0.866.
  CHECK(r.model.feature[0] == 2);
  CHECK(r.rounds[0].z == doctest::Approx(0.5).epsilon(1e-6));
  // Round 1 leaves positive #3 wrong (h(bin 1) = 1/2 ln(1/4)); bin 0 holds
  // only positives, so their weight all but vanishes. Renormalised: pos #3
  // 1/2, each negative 1/8. Round 2: dimension 0 gives Z = 2 sqrt(.5 * .375)
  // = 0.866, dimension 2 gives 1, dimension 1 (pos #3 and negatives 5, 7 in
  // bin 1) gives 2 sqrt(.5 * .25) = 0.707 (+ the vanishing positives' share).
  CHECK(r.model.feature[1] == 1);
  CHECK(r.rounds[1].z == doctest::Approx(std::sqrt(0.5)).epsilon(0.01));
  CHECK(r.model.outputs[2 * 1 + 1] == doctest::Approx(0.5 * std::log(2.0)).epsilon(1e-3));
  CHECK(r.rounds[0].train_error == doctest::Approx(1.0 / 8));
  CHECK(r.rounds[1].train_error == doctest::Approx(1.0 / 8));
}

TEST_CASE("a separable toy set reaches zero training error") {
  // 200 samples, 20 dimensions of noise codes; dimension 13 carries the label
  // (positives in bins 8..15, negatives in 0..7), with an interleaving that
  // no single other dimension explains.
  Rng rng(5);
  std::vector<std::int8_t> y;
  std::vector<std::vector<int>> codes(20);
  for (int i = 0; i < 200; ++i) {
    const bool pos = (i * 7) % 3 == 0;
    y.push_back(pos ? 1 : -1);
    for (int d = 0; d < 20; ++d) {
      int c = int(rng() % 16);
      if (d == 13) c = pos ? 8 + int(rng() % 8) : int(rng() % 8);
      codes[std::size_t(d)].push_back(c);
    }
  }
  BoostOptions o;
  o.weak = 10;
  o.bins = 16;
  const BoostResult r = train_real_adaboost(toy_codes(codes, 16), y, toy_hog(20), o);
  CHECK(r.model.feature[0] == 13);
  CHECK(r.rounds.back().train_error == 0.0);
  // The model scores the (bin-centre) values of each sample with the right sign.
  for (int i = 0; i < 200; ++i) {
    std::vector<float> x(20);
    for (int d = 0; d < 20; ++d) x[std::size_t(d)] = float(codes[std::size_t(d)][std::size_t(i)]) + 0.5f;
    CHECK((r.model.score(x.data()) > 0) == (y[std::size_t(i)] > 0));
  }
}

TEST_CASE("identical models from 1 and 2 threads") {
  Rng rng(9);
  const int N = 3000, D = 64;
  std::vector<std::int8_t> y;
  std::vector<std::vector<int>> codes(D);
  for (int i = 0; i < N; ++i) {
    const bool pos = rng() % 2;
    y.push_back(pos ? 1 : -1);
    for (int d = 0; d < D; ++d) {
      int c = int(rng() % 32);
      if (d % 7 == 0 && pos) c = std::min(31, c + int(d / 7) + 2);  // weakly informative dimensions
      codes[std::size_t(d)].push_back(c);
    }
  }
  const QuantisedFeatures q = toy_codes(codes, 32);
  BoostOptions o;
  o.weak = 30;
  o.bins = 32;
  o.threads = 1;
  const BoostResult a = train_real_adaboost(q, y, toy_hog(D), o);
  o.threads = 2;
  const BoostResult b = train_real_adaboost(q, y, toy_hog(D), o);
  CHECK(a.model.feature == b.model.feature);
  CHECK(a.model.outputs == b.model.outputs);  // bit-identical
  CHECK(a.rounds.back().train_error < 0.4);
}

TEST_CASE("training refuses empty, one-class and mismatched input") {
  const QuantisedFeatures q = toy_codes({{0, 1, 0, 1}}, 2);
  BoostOptions o;
  o.bins = 2;
  CHECK_THROWS_AS(train_real_adaboost(q, {1, 1, 1, 1}, toy_hog(1), o), InputError);
  CHECK_THROWS_AS(train_real_adaboost(q, {1, -1}, toy_hog(1), o), InputError);
  CHECK_THROWS_AS(train_real_adaboost(q, {1, -1, 1, -1}, toy_hog(5), o), InputError);
  QuantisedFeatures empty;
  CHECK_THROWS_AS(train_real_adaboost(empty, {}, toy_hog(1), o), InputError);
}

TEST_CASE("boost section of configs/paper.yaml equals the defaults; bad values are refused") {
  const auto cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const BoostOptions o = BoostOptions::from_yaml(cfg.child("boost"));
  const BoostOptions d;
  CHECK(o.weak == d.weak);
  CHECK(o.bins == d.bins);
  CHECK(o.eps == d.eps);
  CHECK(o.balanced_init == d.balanced_init);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{bins: 1}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{weka: 3}"), "x.yaml", "boost")), InputError);
}
