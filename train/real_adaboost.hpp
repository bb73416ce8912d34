#pragma once
// Real AdaBoost (Schapire & Singer 1999, confidence-rated predictions) with
// domain-partitioning weak learners on quantised HOG features. Each round:
//   for every dimension d (OpenMP across d): W+_j, W-_j = weight of positives
//   and negatives whose code in d is j; Z_d = 2 sum_j sqrt(W+_j W-_j);
//   pick the d with the smallest Z (ties: lowest d), h_j = 1/2 ln((W+_j + eps)
//   / (W-_j + eps)); w_i *= exp(-y_i h(x_i)), renormalise.
// Joint weak learners (weak_kind joint; Mita et al. ICCV 2005): after the
// single-dimension search above picks d1, a second pass over the candidate
// partners d2 (all dimensions, or the joint_candidates with the smallest
// single Z of this round) builds the J x J joint histograms of (d1, d2), each
// code coarsened to J bins; the pair with the smallest joint Z is the round's
// learner, one output per joint cell by the same (smoothed) formula.
// Every sum runs in a fixed order inside one thread, so the model is the same
// for any thread count.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/config.hpp"
#include "train/features.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {

struct BoostOptions {
  int weak = 500;      // number of weak learners D (Eq. 8); the paper does not say, 500 is the issue's
  int bins = 16;       // B bins per dimension (our choice: 16 gave T1 EER 0.147 vs 0.151 for 32, 0.162 for 64)
  double eps = -1;     // <= 0: 1 / number of samples (Schapire & Singer's suggested order)
  bool balanced_init = true;  // initial weights give each class half the mass (our choice; S&S use uniform)
  double shrinkage = 0.5;     // learning rate nu in (0, 1]: each weak learner's outputs are scaled by it (ours, T1-measured)
  double smoothing = 0.5;     // s in [0, 1): bin weights blended with their neighbours' before h (ours, T1-measured);
                              // Z is then the loss of those outputs, sum W+ e^-h + W- e^h
  double range_quantile = 0;  // q in [0, 0.5): bin range of a dimension from its q and 1-q quantiles, not min / max
  WeakKind weak_kind = WeakKind::joint;  // single | joint (pairs of dimensions; ours, T1-measured)
  int joint_bins = 16;        // J: bins per dimension of a joint learner's J x J domain, 2..min(bins, 16)
  int joint_candidates = 1000;  // partners searched per round: 0 = all dimensions, K = the K best single ones (ours, T1-measured)
  int threads = 1;

  // Section `boost`: weak, bins, eps, balanced_init, shrinkage, smoothing, range_quantile,
  // weak_kind, joint_bins, joint_candidates.
  static BoostOptions from_yaml(const ConfigReader& section);
};

struct BoostRound {
  int feature = -1;
  int feature2 = -1;       // joint learners: the partner dimension
  double z = 0;            // Schapire-Singer Z of the chosen learner (joint: of the pair)
  double z_single = 0;     // joint learners: Z of the first dimension alone
  double train_error = 0;  // of H after this round, threshold 0
};

struct BoostResult {
  BoostedModel model;
  std::vector<BoostRound> rounds;
};

// labels: +1 / -1 per sample (q.samples of them). `on_round(t)` is called
// after each round (progress). InputError on empty or one-class data.
BoostResult train_real_adaboost(const QuantisedFeatures& q, const std::vector<std::int8_t>& labels,
                                const HogParams& hog, const BoostOptions& opt,
                                const std::function<void(int)>& on_round = {});

}  // namespace tagalong
