#include "train/real_adaboost.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace tagalong {

BoostOptions BoostOptions::from_yaml(const ConfigReader& c) {
  c.allow_only({"weak", "bins", "eps", "balanced_init", "shrinkage", "smoothing", "range_quantile"});
  BoostOptions o;
  c.get("weak", o.weak);
  c.get("bins", o.bins);
  c.get("eps", o.eps);
  c.get("balanced_init", o.balanced_init);
  c.get("shrinkage", o.shrinkage);
  c.get("smoothing", o.smoothing);
  c.get("range_quantile", o.range_quantile);
  if (o.weak < 1) c.fail("weak", "must be at least 1");
  if (o.bins < 2 || o.bins > 256) c.fail("bins", "must be in 2..256");
  if (!std::isfinite(o.eps)) c.fail("eps", "must be finite");
  if (!(o.shrinkage > 0 && o.shrinkage <= 1)) c.fail("shrinkage", "must be in (0, 1]");
  if (!(o.smoothing >= 0 && o.smoothing < 1)) c.fail("smoothing", "must be in [0, 1)");
  if (!(o.range_quantile >= 0 && o.range_quantile < 0.5)) c.fail("range_quantile", "must be in [0, 0.5)");
  return o;
}

namespace {

// Per-bin weights of positives [0, B) and negatives [B, 2B) of up to kGroup
// dimensions in one pass over the samples (positives first): each sample's
// weight is loaded once for all of them, and even and odd samples go to
// separate partial histograms, so neighbouring samples in the same bin do not
// wait for each other. Partial sums are float (each holds at most half of one
// class), combined in double. A dimension's result depends only on its own
// codes and the weights, never on the group it is in.
constexpr int kGroup = 4;

void bin_weights(const std::uint8_t* const* code, int ndims, const float* w, int n_pos, int n, int B, double* const* out) {
  alignas(64) float h[kGroup][2][2 * 256];
  for (int g = 0; g < ndims; ++g)
    for (auto& row : h[g]) std::fill(row, row + 2 * B, 0.f);
  auto run = [&](int begin, int end, int off) {
    if (ndims == kGroup) {
      const std::uint8_t *c0 = code[0], *c1 = code[1], *c2 = code[2], *c3 = code[3];
      int i = begin;
      for (; i + 2 <= end; i += 2) {
        const float w0 = w[i], w1 = w[i + 1];
        h[0][0][off + c0[i]] += w0;
        h[1][0][off + c1[i]] += w0;
        h[2][0][off + c2[i]] += w0;
        h[3][0][off + c3[i]] += w0;
        h[0][1][off + c0[i + 1]] += w1;
        h[1][1][off + c1[i + 1]] += w1;
        h[2][1][off + c2[i + 1]] += w1;
        h[3][1][off + c3[i + 1]] += w1;
      }
      for (; i < end; ++i)
        for (int g = 0; g < kGroup; ++g) h[g][i & 1][off + code[g][i]] += w[i];
    } else {
      for (int i = begin; i < end; ++i)
        for (int g = 0; g < ndims; ++g) h[g][i & 1][off + code[g][i]] += w[i];
    }
  };
  // Parity by absolute index keeps each partial sum's order fixed.
  run(0, n_pos, 0);
  run(n_pos, n, B);
  for (int g = 0; g < ndims; ++g)
    for (int j = 0; j < 2 * B; ++j) out[g][j] = double(h[g][0][j]) + double(h[g][1][j]);
}

// Confidence of each bin, h_j = 1/2 ln((W+_j + eps) / (W-_j + eps)), from
// the bin weights W (positives [0, B), negatives [B, 2B)), after smoothing:
// each bin's weights blended with its neighbours' (an end bin counts its one
// neighbour twice), so sparsely filled bins borrow support.
void bin_confidences(const double* W, int B, double eps, double s, double* h) {
  auto smoothed = [&](const double* Wc, int j) {
    if (s <= 0 || B < 2) return Wc[j];
    const double left = j > 0 ? Wc[j - 1] : Wc[j + 1], right = j + 1 < B ? Wc[j + 1] : Wc[j - 1];
    return (1 - s) * Wc[j] + 0.5 * s * (left + right);
  };
  for (int j = 0; j < B; ++j) h[j] = 0.5 * std::log((smoothed(W, j) + eps) / (smoothed(W + B, j) + eps));
}

// Schapire-Singer Z of a dimension: 2 sum_j sqrt(W+_j W-_j) is the minimum
// over all outputs; with smoothing the outputs are not the minimisers, so Z is
// evaluated for the outputs actually used, sum_j W+_j e^-h_j + W-_j e^h_j
// (else a dimension whose smoothed outputs do nothing could win every round).
double learner_z(const double* W, int B, double eps, double s) {
  double z = 0;
  if (s <= 0) {
    for (int j = 0; j < B; ++j) z += std::sqrt(W[j] * W[B + j]);
    return 2 * z;
  }
  double h[256];
  bin_confidences(W, B, eps, s, h);
  for (int j = 0; j < B; ++j) z += W[j] * std::exp(-h[j]) + W[B + j] * std::exp(h[j]);
  return z;
}

}  // namespace

BoostResult train_real_adaboost(const QuantisedFeatures& q, const std::vector<std::int8_t>& labels,
                                const HogParams& hog, const BoostOptions& opt,
                                const std::function<void(int)>& on_round) {
  const int N = q.samples, D = q.dims, B = q.bins;
  if (N == 0 || D == 0) throw InputError("", "samples", "no training samples");
  if (int(labels.size()) != N) throw InputError("", "labels", "label count differs from the sample count");
  if (D != hog.descriptor_size()) throw InputError("", "hog", "features do not have the HOG descriptor size");
  if (opt.weak < 1) throw InputError("", "boost.weak", "must be at least 1");
  if (!(opt.shrinkage > 0 && opt.shrinkage <= 1)) throw InputError("", "boost.shrinkage", "must be in (0, 1]");
  if (!(opt.smoothing >= 0 && opt.smoothing < 1)) throw InputError("", "boost.smoothing", "must be in [0, 1)");
  // Positives first, both classes in their original order.
  std::vector<int> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  std::stable_partition(order.begin(), order.end(), [&](int i) { return labels[std::size_t(i)] > 0; });
  const int P = int(std::count_if(labels.begin(), labels.end(), [](std::int8_t y) { return y > 0; }));
  if (P == 0 || P == N) throw InputError("", "labels", "training needs both pedestrians and non-pedestrians");
  std::vector<std::uint8_t> codes(q.codes.size());
#pragma omp parallel for schedule(static) num_threads(std::max(1, opt.threads))
  for (int d = 0; d < D; ++d) {
    const std::uint8_t* src = q.dim(d);
    std::uint8_t* dst = codes.data() + std::size_t(d) * N;
    for (int i = 0; i < N; ++i) dst[i] = src[order[std::size_t(i)]];
  }

  std::vector<float> w(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i)
    w[std::size_t(i)] = opt.balanced_init ? float(i < P ? 0.5 / P : 0.5 / (N - P)) : float(1.0 / N);
  const double eps = opt.eps > 0 ? opt.eps : 1.0 / N;
  std::vector<double> F(std::size_t(N), 0.0);  // strong value H of each sample so far
  std::vector<double> z(static_cast<std::size_t>(D));
  std::vector<double> W_all(std::size_t(D) * 2 * B);  // this round's bin weights of every dimension

  BoostResult res;
  BoostedModel& m = res.model;
  m.hog = hog;
  m.bins = B;
  for (int t = 0; t < opt.weak; ++t) {
    const int groups = (D + kGroup - 1) / kGroup;
#pragma omp parallel for schedule(static) num_threads(std::max(1, opt.threads))
    for (int g = 0; g < groups; ++g) {
      const int d0 = g * kGroup, nd = std::min(kGroup, D - d0);
      const std::uint8_t* code[kGroup];
      double* out[kGroup];
      for (int k = 0; k < nd; ++k) {
        code[k] = codes.data() + std::size_t(d0 + k) * N;
        out[k] = W_all.data() + std::size_t(d0 + k) * 2 * B;
      }
      bin_weights(code, nd, w.data(), P, N, B, out);
      for (int k = 0; k < nd; ++k) z[std::size_t(d0 + k)] = learner_z(out[k], B, eps, opt.smoothing);
    }
    int best = 0;
    for (int d = 1; d < D; ++d)
      if (z[std::size_t(d)] < z[std::size_t(best)]) best = d;  // strict: ties keep the lowest index

    const double* W = W_all.data() + std::size_t(best) * 2 * B;
    const std::uint8_t* code = codes.data() + std::size_t(best) * N;
    m.feature.push_back(best);
    m.lo.push_back(q.lo[std::size_t(best)]);
    m.inv_width.push_back(q.inv_width[std::size_t(best)]);
    std::vector<float> h(static_cast<std::size_t>(B));
    std::vector<double> conf(static_cast<std::size_t>(B));
    bin_confidences(W, B, eps, opt.smoothing, conf.data());
    for (int j = 0; j < B; ++j) h[std::size_t(j)] = float(opt.shrinkage * conf[std::size_t(j)]);
    m.outputs.insert(m.outputs.end(), h.begin(), h.end());

    // Reweight with the stored (float) outputs, exactly what inference uses.
    std::vector<float> up(static_cast<std::size_t>(B)), down(static_cast<std::size_t>(B));
    for (int j = 0; j < B; ++j) {
      up[std::size_t(j)] = float(std::exp(-double(h[std::size_t(j)])));
      down[std::size_t(j)] = float(std::exp(double(h[std::size_t(j)])));
    }
    double sum = 0;
    std::size_t wrong = 0;
    for (int i = 0; i < N; ++i) {
      const int j = code[i];
      const bool pos = i < P;
      w[std::size_t(i)] *= pos ? up[std::size_t(j)] : down[std::size_t(j)];
      sum += w[std::size_t(i)];
      F[std::size_t(i)] += h[std::size_t(j)];
      wrong += pos ? (F[std::size_t(i)] <= 0) : (F[std::size_t(i)] > 0);
    }
    if (!(sum > 0) || !std::isfinite(sum)) throw RuntimeError("boosting weights degenerated at round " + std::to_string(t));
    const float inv = float(1.0 / sum);
    for (float& v : w) v *= inv;
    res.rounds.push_back({best, z[std::size_t(best)], double(wrong) / N});
    if (on_round) on_round(t);
  }
  m.training_samples = N;
  m.metrics["train_error"] = res.rounds.back().train_error;
  return res;
}

}  // namespace tagalong
