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
  o.weak_kind = WeakKind::single;
  o.weak = 1;
  o.bins = 2;
  o.eps = 1e-3;
  o.shrinkage = 1;  // the plain Schapire-Singer round (the defaults regularise)
  o.smoothing = 0;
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
  o.weak_kind = WeakKind::single;
  o.weak = 2;
  o.bins = 2;
  o.eps = 1e-9;
  o.shrinkage = 1;
  o.smoothing = 0;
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

TEST_CASE("a joint weak learner round matches hand-computed joint bin weights, Z and outputs") {
  // B = 4 bins coarsened to J = 2 (codes 0, 1 -> 0; 2, 3 -> 1); the toys use
  // codes 0 and 3 only. 4 positives, 4 negatives, weights 1/8 each.
  //   dim 0 (a): pos 0,0,0,1  neg 0,0,1,1   single Z = 2 (sqrt(3/8 2/8) + sqrt(1/8 2/8)) = 0.9659
  //   dim 1 (b): pos 0,0,0,1  neg 1,1,0,0   single Z = 0.9659 (tie: dim 0 is first)
  //   dim 2 (c): pos 0,0,1,1  neg 0,0,1,1   single Z = 1
  // Joint (a, b): pos cells (0,0) x3, (1,1); neg (0,1) x2, (1,0) x2: separable, Z = 0.
  // Joint (a, c): pos (0,0) x2, (0,1), (1,1); neg (0,0) x2, (1,1) x2:
  //   Z = 2 (sqrt(2/8 2/8) + sqrt(1/8 2/8)) = 0.854. So the partner is dim 1.
  const std::vector<std::int8_t> y = {1, 1, 1, 1, -1, -1, -1, -1};
  auto c = [](std::vector<int> v) {
    for (int& x : v) x *= 3;
    return v;
  };
  const QuantisedFeatures q = toy_codes({c({0, 0, 0, 1, 0, 0, 1, 1}), c({0, 0, 0, 1, 1, 1, 0, 0}),
                                         c({0, 0, 1, 1, 0, 0, 1, 1})}, 4);
  BoostOptions o;
  o.weak = 1;
  o.bins = 4;
  o.eps = 1e-3;
  o.shrinkage = 1;
  o.smoothing = 0;
  o.weak_kind = WeakKind::joint;
  o.joint_bins = 2;
  const BoostResult r = train_real_adaboost(q, y, toy_hog(3), o);
  REQUIRE(r.model.weak_count() == 1);
  REQUIRE(r.model.joint());
  CHECK(r.model.cells() == 4);
  CHECK(r.model.feature[0] == 0);
  CHECK(r.model.feature2[0] == 1);
  CHECK(r.rounds[0].z_single == doctest::Approx(0.25 * (std::sqrt(6.0) + std::sqrt(2.0))).epsilon(1e-6));
  CHECK(r.rounds[0].z == doctest::Approx(0.0));
  // Outputs per cell a * 2 + b: (0,0) 3/8 vs 0, (0,1) 0 vs 2/8, (1,0) 0 vs 2/8, (1,1) 1/8 vs 0.
  const double e = 1e-3;
  CHECK(r.model.outputs[0] == doctest::Approx(0.5 * std::log((3.0 / 8 + e) / e)).epsilon(1e-6));
  CHECK(r.model.outputs[1] == doctest::Approx(0.5 * std::log(e / (2.0 / 8 + e))).epsilon(1e-6));
  CHECK(r.model.outputs[2] == doctest::Approx(0.5 * std::log(e / (2.0 / 8 + e))).epsilon(1e-6));
  CHECK(r.model.outputs[3] == doctest::Approx(0.5 * std::log((1.0 / 8 + e) / e)).epsilon(1e-6));
  CHECK(r.rounds[0].train_error == 0.0);
  // Inference reads the same cells from descriptor values (bin = floor(v)).
  std::vector<float> x = {3.5f, 0.2f, 0.f};  // cell (1, 0)
  CHECK(r.model.score(x.data()) == doctest::Approx(r.model.outputs[2]));
  x = {1.9f, 2.1f, 0.f};  // codes 1, 2 -> cell (0, 1)
  CHECK(r.model.score(x.data()) == doctest::Approx(r.model.outputs[1]));

  // Joint smoothing s = 0.2, separable: along b, then along a, each as the
  // 1-D rule (J = 2: W' = 0.8 W + 0.2 W_other). Dims 0 and 1 only.
  //   T+ = (0.3, 0.075; 0.025, 0.1)   S+ = (0.245, 0.08; 0.08, 0.095)
  //   T- = (0.05, 0.2; 0.2, 0.05)     S- = (0.08, 0.17; 0.17, 0.08)
  const QuantisedFeatures q2 = toy_codes({c({0, 0, 0, 1, 0, 0, 1, 1}), c({0, 0, 0, 1, 1, 1, 0, 0})}, 4);
  o.smoothing = 0.2;
  o.eps = 1e-2;
  const BoostResult s = train_real_adaboost(q2, y, toy_hog(2), o);
  const double Sp[4] = {0.245, 0.08, 0.08, 0.095}, Sn[4] = {0.08, 0.17, 0.17, 0.08};
  const double Wp[4] = {3.0 / 8, 0, 0, 1.0 / 8}, Wn[4] = {0, 2.0 / 8, 2.0 / 8, 0};
  double z = 0;
  for (int k = 0; k < 4; ++k) {
    const double h = 0.5 * std::log((Sp[k] + 1e-2) / (Sn[k] + 1e-2));
    CHECK(s.model.outputs[std::size_t(k)] == doctest::Approx(h).epsilon(1e-5));
    z += Wp[k] * std::exp(-h) + Wn[k] * std::exp(h);
  }
  CHECK(s.rounds[0].z == doctest::Approx(z).epsilon(1e-6));

  // joint_bins must fit the quantiser's bins.
  o.joint_bins = 5;
  CHECK_THROWS_AS(train_real_adaboost(q2, y, toy_hog(2), o), InputError);
}

TEST_CASE("joint_candidates limits the partner search to the best single dimensions") {
  // 2 bins, J = 2, weights 1/8.
  //   dim 0 (a): pos 0,0,0,1  neg 0,1,1,1  single Z = 4 sqrt(3)/8 = 0.866 (first)
  //   dim 1 (b): pos 0,0,1,1  neg 1,0,0,1  single Z = 1 (useless alone)
  //   dim 2 (c): pos 0,0,0,1  neg 0,0,1,1  single Z = 2 (sqrt(6) + sqrt(2)) / 8 = 0.966
  // Joint (a, b): pos (0,0) x2, (0,1), (1,1); neg (0,1), (1,0) x2, (1,1): Z = 2 (1/8 + 1/8) = 0.5.
  // Joint (a, c): pos (0,0) x3, (1,1); neg (0,0), (1,0), (1,1) x2: Z = 2 (sqrt(3) + sqrt(2)) / 8 = 0.787.
  // All partners: dim 1; only the best single one (joint_candidates 1): dim 2.
  const std::vector<std::int8_t> y = {1, 1, 1, 1, -1, -1, -1, -1};
  const QuantisedFeatures q =
      toy_codes({{0, 0, 0, 1, 0, 1, 1, 1}, {0, 0, 1, 1, 1, 0, 0, 1}, {0, 0, 0, 1, 0, 0, 1, 1}}, 2);
  BoostOptions o;
  o.weak = 1;
  o.bins = 2;
  o.joint_bins = 2;
  o.eps = 1e-3;
  o.shrinkage = 1;
  o.smoothing = 0;
  o.weak_kind = WeakKind::joint;
  const BoostResult all = train_real_adaboost(q, y, toy_hog(3), o);
  CHECK(all.model.feature[0] == 0);
  CHECK(all.rounds[0].z_single == doctest::Approx(std::sqrt(3.0) / 2).epsilon(1e-6));
  CHECK(all.model.feature2[0] == 1);
  CHECK(all.rounds[0].z == doctest::Approx(0.5).epsilon(1e-6));
  o.joint_candidates = 1;
  const BoostResult one = train_real_adaboost(q, y, toy_hog(3), o);
  CHECK(one.model.feature[0] == 0);
  CHECK(one.model.feature2[0] == 2);
  CHECK(one.rounds[0].z == doctest::Approx(2 * (std::sqrt(3.0) + std::sqrt(2.0)) / 8).epsilon(1e-6));
}

TEST_CASE("shrinkage scales the outputs; smoothing blends each bin's weights with its neighbours'") {
  // 3 bins, one dimension. Balanced weights: positives 1/6 each (3), negatives 1/6 each (3).
  // Codes: pos 0,0,1  neg 1,2,2  ->  W+ = (2/6, 1/6, 0), W- = (0, 1/6, 2/6).
  const std::vector<std::int8_t> y = {1, 1, 1, -1, -1, -1};
  const QuantisedFeatures q = toy_codes({{0, 0, 1, 1, 2, 2}}, 3);
  BoostOptions o;
  o.weak_kind = WeakKind::single;
  o.weak = 1;
  o.bins = 3;
  o.eps = 1e-2;
  o.shrinkage = 0.25;
  o.smoothing = 0;
  const BoostResult a = train_real_adaboost(q, y, toy_hog(1), o);
  CHECK(a.model.outputs[0] == doctest::Approx(0.25 * 0.5 * std::log((2.0 / 6 + 1e-2) / 1e-2)).epsilon(1e-6));
  CHECK(a.model.outputs[1] == doctest::Approx(0.0).epsilon(1e-6));
  // Smoothing s = 0.5: W'_j = 0.5 W_j + 0.25 (W_{j-1} + W_{j+1}), an end bin
  // counting its one neighbour twice: W+' = (2/6 * .5 + 1/6 * .5, 2/6 * .25 + 1/6 * .5, 1/6 * .5)
  //   = (3/12, 2/12, 1/12), W-' mirrored = (1/12, 2/12, 3/12). Z is then the loss of
  // these outputs on the raw weights: sum_j W+_j e^-h_j + W-_j e^h_j = 2/6 + 4/6 e^-h_0.
  o.shrinkage = 1;
  o.smoothing = 0.5;
  const BoostResult b = train_real_adaboost(q, y, toy_hog(1), o);
  CHECK(b.model.outputs[0] == doctest::Approx(0.5 * std::log((3.0 / 12 + 1e-2) / (1.0 / 12 + 1e-2))).epsilon(1e-6));
  CHECK(b.model.outputs[1] == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(b.model.outputs[2] == doctest::Approx(0.5 * std::log((1.0 / 12 + 1e-2) / (3.0 / 12 + 1e-2))).epsilon(1e-6));
  const double h0 = 0.5 * std::log((3.0 / 12 + 1e-2) / (1.0 / 12 + 1e-2));
  CHECK(b.rounds[0].z == doctest::Approx(2.0 / 6 + 4.0 / 6 * std::exp(-h0)).epsilon(1e-6));
  o.smoothing = 1.0;
  CHECK_THROWS_AS(train_real_adaboost(q, y, toy_hog(1), o), InputError);
  o.smoothing = 0;
  o.shrinkage = 0;
  CHECK_THROWS_AS(train_real_adaboost(q, y, toy_hog(1), o), InputError);
}

TEST_CASE("range_quantile takes the bin range from quantiles, so an outlier does not stretch the bins") {
  // One dimension, values 0..99 plus an outlier 1000. Min/max: width 1000/10
  // per bin, so 0..99 all fall in bin 0. With q = 0.01 (k = 1 of 101 sorted
  // values from each end): range [1, 99], width 9.8, the outlier in the last bin.
  FeatureMatrix f;
  f.dims = 1;
  for (int i = 0; i < 100; ++i) f.values.push_back(float(i));
  f.values.push_back(1000.f);
  f.rows = int(f.values.size());
  const QuantisedFeatures plain = quantise_features(f, 10, 1);
  CHECK(plain.lo[0] == 0.f);
  CHECK(plain.dim(0)[99] == 0);
  const QuantisedFeatures robust = quantise_features(f, 10, 2, 0.01);
  CHECK(robust.lo[0] == 1.f);
  CHECK(robust.inv_width[0] == doctest::Approx(10.0 / 98.0));
  CHECK(robust.dim(0)[0] == 0);    // below the range: first bin
  CHECK(robust.dim(0)[60] == 6);   // (60 - 1) / 9.8 = 6.02
  CHECK(robust.dim(0)[100] == 9);  // the outlier: last bin
  CHECK_THROWS_AS(quantise_features(f, 10, 1, 0.5), InputError);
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
  o.weak_kind = WeakKind::single;
  o.weak = 30;
  o.bins = 32;
  o.threads = 1;
  const BoostResult a = train_real_adaboost(q, y, toy_hog(D), o);
  o.threads = 2;
  const BoostResult b = train_real_adaboost(q, y, toy_hog(D), o);
  CHECK(a.model.feature == b.model.feature);
  CHECK(a.model.outputs == b.model.outputs);  // bit-identical
  CHECK(a.rounds.back().train_error < 0.4);
  // Joint learners, all partners and the best 10.
  o.weak_kind = WeakKind::joint;
  o.joint_bins = 8;
  for (int cand : {0, 10}) {
    o.joint_candidates = cand;
    o.threads = 1;
    const BoostResult ja = train_real_adaboost(q, y, toy_hog(D), o);
    o.threads = 2;
    const BoostResult jb = train_real_adaboost(q, y, toy_hog(D), o);
    CHECK(ja.model.feature == jb.model.feature);
    CHECK(ja.model.feature2 == jb.model.feature2);
    CHECK(ja.model.outputs == jb.model.outputs);
    CHECK(ja.rounds.back().train_error < 0.4);
  }
}

TEST_CASE("training refuses empty, one-class and mismatched input") {
  const QuantisedFeatures q = toy_codes({{0, 1, 0, 1}}, 2);
  BoostOptions o;
  o.weak_kind = WeakKind::single;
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
  CHECK(o.shrinkage == d.shrinkage);
  CHECK(o.smoothing == d.smoothing);
  CHECK(o.range_quantile == d.range_quantile);
  CHECK(o.weak_kind == d.weak_kind);
  CHECK(o.joint_bins == d.joint_bins);
  CHECK(o.joint_candidates == d.joint_candidates);
  const BoostOptions j = BoostOptions::from_yaml(ConfigReader(YAML::Load("{weak_kind: joint, joint_bins: 4}"), "x.yaml", "boost"));
  CHECK(j.weak_kind == WeakKind::joint);
  CHECK(j.joint_bins == 4);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{weak_kind: triple}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{weak_kind: joint, joint_bins: 17}"), "x.yaml", "boost")),
                  InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{joint_candidates: -1}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{shrinkage: 0}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{smoothing: 1}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{bins: 1}"), "x.yaml", "boost")), InputError);
  CHECK_THROWS_AS(BoostOptions::from_yaml(ConfigReader(YAML::Load("{weka: 3}"), "x.yaml", "boost")), InputError);
}
