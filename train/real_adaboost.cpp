#include "train/real_adaboost.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace tagalong {

BoostOptions BoostOptions::from_yaml(const ConfigReader& c) {
  c.allow_only({"weak", "bins", "eps", "balanced_init"});
  BoostOptions o;
  c.get("weak", o.weak);
  c.get("bins", o.bins);
  c.get("eps", o.eps);
  c.get("balanced_init", o.balanced_init);
  if (o.weak < 1) c.fail("weak", "must be at least 1");
  if (o.bins < 2 || o.bins > 256) c.fail("bins", "must be in 2..256");
  if (!std::isfinite(o.eps)) c.fail("eps", "must be finite");
  return o;
}

namespace {

// Per-bin weights of positives [0, B) and negatives [B, 2B) of one dimension.
// Samples are ordered positives first; four partial histograms break the
// store-to-load chain when neighbouring samples share a bin. Partial sums are
// float (each holds at most a quarter of the samples), combined in double.
void bin_weights(const std::uint8_t* code, const float* w, int n_pos, int n, int B, double* out) {
  float h[4][2 * 256];
  for (auto& row : h) std::fill(row, row + 2 * B, 0.f);
  auto run = [&](int begin, int end, int off) {
    int i = begin;
    for (; i + 4 <= end; i += 4) {
      h[0][off + code[i]] += w[i];
      h[1][off + code[i + 1]] += w[i + 1];
      h[2][off + code[i + 2]] += w[i + 2];
      h[3][off + code[i + 3]] += w[i + 3];
    }
    for (; i < end; ++i) h[0][off + code[i]] += w[i];
  };
  run(0, n_pos, 0);
  run(n_pos, n, B);
  for (int j = 0; j < 2 * B; ++j) out[j] = (double(h[0][j]) + double(h[1][j])) + (double(h[2][j]) + double(h[3][j]));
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

  BoostResult res;
  BoostedModel& m = res.model;
  m.hog = hog;
  m.bins = B;
  for (int t = 0; t < opt.weak; ++t) {
#pragma omp parallel for schedule(static) num_threads(std::max(1, opt.threads))
    for (int d = 0; d < D; ++d) {
      double W[512];
      bin_weights(codes.data() + std::size_t(d) * N, w.data(), P, N, B, W);
      double s = 0;
      for (int j = 0; j < B; ++j) s += std::sqrt(W[j] * W[B + j]);
      z[std::size_t(d)] = 2 * s;
    }
    int best = 0;
    for (int d = 1; d < D; ++d)
      if (z[std::size_t(d)] < z[std::size_t(best)]) best = d;  // strict: ties keep the lowest index

    double W[512];
    const std::uint8_t* code = codes.data() + std::size_t(best) * N;
    bin_weights(code, w.data(), P, N, B, W);
    m.feature.push_back(best);
    m.lo.push_back(q.lo[std::size_t(best)]);
    m.inv_width.push_back(q.inv_width[std::size_t(best)]);
    std::vector<float> h(static_cast<std::size_t>(B));
    for (int j = 0; j < B; ++j) h[std::size_t(j)] = float(0.5 * std::log((W[j] + eps) / (W[B + j] + eps)));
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
