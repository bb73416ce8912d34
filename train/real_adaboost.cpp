#include "train/real_adaboost.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace tagalong {

BoostOptions BoostOptions::from_yaml(const ConfigReader& c) {
  c.allow_only({"weak", "bins", "eps", "balanced_init", "shrinkage", "smoothing", "range_quantile", "weak_kind",
                "joint_bins", "joint_candidates"});
  BoostOptions o;
  c.get("weak", o.weak);
  c.get("bins", o.bins);
  c.get("eps", o.eps);
  c.get("balanced_init", o.balanced_init);
  c.get("shrinkage", o.shrinkage);
  c.get("smoothing", o.smoothing);
  c.get("range_quantile", o.range_quantile);
  std::string kind = weak_kind_name(o.weak_kind);
  c.get("weak_kind", kind);
  if (kind == "joint") o.weak_kind = WeakKind::joint;
  else if (kind == "single") o.weak_kind = WeakKind::single;
  else c.fail("weak_kind", "must be single or joint, got '" + kind + "'");
  c.get("joint_bins", o.joint_bins);
  c.get("joint_candidates", o.joint_candidates);
  if (o.weak_kind == WeakKind::joint && (o.joint_bins < 2 || o.joint_bins > std::min(o.bins, 16)))
    c.fail("joint_bins", "must be in 2..min(bins, 16)");
  if (o.joint_candidates < 0) c.fail("joint_candidates", "must be 0 (all) or positive");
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

// `cell(g, i)`: the bin of sample i for dimension g of the group (single
// learners: its code; joint: the joint cell with the round's first dimension).
template <class Cell>
void bin_weights(const Cell& cell, int ndims, const float* w, int n_pos, int n, int B, double* const* out) {
  alignas(64) float h[kGroup][2][2 * 256];
  for (int g = 0; g < ndims; ++g)
    for (auto& row : h[g]) std::fill(row, row + 2 * B, 0.f);
  auto run = [&](int begin, int end, int off) {
    if (ndims == kGroup) {
      int i = begin;
      for (; i + 2 <= end; i += 2) {
        const float w0 = w[i], w1 = w[i + 1];
        h[0][0][off + cell(0, i)] += w0;
        h[1][0][off + cell(1, i)] += w0;
        h[2][0][off + cell(2, i)] += w0;
        h[3][0][off + cell(3, i)] += w0;
        h[0][1][off + cell(0, i + 1)] += w1;
        h[1][1][off + cell(1, i + 1)] += w1;
        h[2][1][off + cell(2, i + 1)] += w1;
        h[3][1][off + cell(3, i + 1)] += w1;
      }
      for (; i < end; ++i)
        for (int g = 0; g < kGroup; ++g) h[g][i & 1][off + cell(g, i)] += w[i];
    } else {
      for (int i = begin; i < end; ++i)
        for (int g = 0; g < ndims; ++g) h[g][i & 1][off + cell(g, i)] += w[i];
    }
  };
  // Parity by absolute index keeps each partial sum's order fixed.
  run(0, n_pos, 0);
  run(n_pos, n, B);
  for (int g = 0; g < ndims; ++g)
    for (int j = 0; j < 2 * B; ++j) out[g][j] = double(h[g][0][j]) + double(h[g][1][j]);
}

// One bin's weight blended with its neighbours' (an end bin counts its one
// neighbour twice), so sparsely filled bins borrow support; `stride` steps
// between neighbours.
double smoothed(const double* Wc, int j, int B, int stride, double s) {
  if (s <= 0 || B < 2) return Wc[std::size_t(j) * stride];
  const int l = j > 0 ? j - 1 : j + 1, r = j + 1 < B ? j + 1 : j - 1;
  return (1 - s) * Wc[std::size_t(j) * stride] + 0.5 * s * (Wc[std::size_t(l) * stride] + Wc[std::size_t(r) * stride]);
}

// Confidence of each bin, h_j = 1/2 ln((W+_j + eps) / (W-_j + eps)), from
// the bin weights W (positives [0, B), negatives [B, 2B)), after smoothing.
void bin_confidences(const double* W, int B, double eps, double s, double* h) {
  for (int j = 0; j < B; ++j)
    h[j] = 0.5 * std::log((smoothed(W, j, B, 1, s) + eps) / (smoothed(W + B, j, B, 1, s) + eps));
}

// Smoothed weights of a J x J joint domain (cell a * J + b; positives
// [0, J*J), negatives [J*J, 2 J*J)): the 1-D rule along b, then along a.
void joint_smoothed(const double* W, int J, double s, double* S) {
  const int C = J * J;
  double T[256];
  for (int c = 0; c < 2; ++c) {
    const double* Wc = W + std::size_t(c) * C;
    for (int a = 0; a < J; ++a)
      for (int b = 0; b < J; ++b) T[a * J + b] = smoothed(Wc + a * J, b, J, 1, s);
    for (int a = 0; a < J; ++a)
      for (int b = 0; b < J; ++b) S[c * C + a * J + b] = smoothed(T + b, a, J, J, s);
  }
}

// Confidences of the joint cells from the smoothed weights.
void joint_confidences(const double* W, int J, double eps, double s, double* h) {
  const int C = J * J;
  double S[2 * 256];
  joint_smoothed(W, J, s, S);
  for (int k = 0; k < C; ++k) h[k] = 0.5 * std::log((S[k] + eps) / (S[C + k] + eps));
}

// Schapire-Singer Z of a learner with C cells: 2 sum_j sqrt(W+_j W-_j) is the
// minimum over all outputs; with smoothing the outputs are not the
// minimisers, so Z is evaluated for the outputs actually used,
// sum_j W+_j e^-h_j + W-_j e^h_j (else a dimension whose smoothed outputs do
// nothing could win every round). `J` > 0: a J x J joint learner (C = J*J).
double learner_z(const double* W, int C, double eps, double s, int J = 0) {
  double z = 0;
  if (s <= 0) {
    for (int j = 0; j < C; ++j) z += std::sqrt(W[j] * W[C + j]);
    return 2 * z;
  }
  // With h = 1/2 ln(a+ / a-), a = smoothed W + eps: e^h = sqrt(a+ / a-), so
  // W+ e^-h + W- e^h = (W+ a- + W- a+) / sqrt(a+ a-): one square root per
  // cell instead of a log and two exps (this loop runs for every dimension
  // and every partner of every round). Empty cells add nothing.
  double S[2 * 256];
  if (J > 0) joint_smoothed(W, J, s, S);
  else
    for (int c = 0; c < 2; ++c)
      for (int j = 0; j < C; ++j) S[c * C + j] = smoothed(W + c * C, j, C, 1, s);
  for (int j = 0; j < C; ++j) {
    const double wp = W[j], wn = W[C + j];
    if (wp == 0 && wn == 0) continue;
    const double ap = S[j] + eps, an = S[C + j] + eps;
    z += (wp * an + wn * ap) / std::sqrt(ap * an);
  }
  return z;
}

// Bin weights (2 * cells per dimension, at W + d * 2 * cells) and Z (z[d])
// of each dimension d in `dims`, OpenMP over groups of kGroup of them;
// `cell_of(codes of d, i)` is sample i's cell. J > 0: joint learners.
template <class CellOf>
void weigh_dimensions(const std::vector<int>& dims, const std::uint8_t* codes, int N, const float* w, int P, int cells,
                      int J, double eps, double s, const CellOf& cell_of, double* W, double* z, int threads) {
  const int n = int(dims.size()), groups = (n + kGroup - 1) / kGroup;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int g = 0; g < groups; ++g) {
    const int k0 = g * kGroup, nd = std::min(kGroup, n - k0);
    const std::uint8_t* code[kGroup];
    double* out[kGroup];
    for (int k = 0; k < nd; ++k) {
      const int d = dims[std::size_t(k0 + k)];
      code[k] = codes + std::size_t(d) * N;
      out[k] = W + std::size_t(d) * 2 * cells;
    }
    bin_weights([&](int k, int i) { return cell_of(code[k], i); }, nd, w, P, N, cells, out);
    for (int k = 0; k < nd; ++k) z[std::size_t(dims[std::size_t(k0 + k)])] = learner_z(out[k], cells, eps, s, J);
  }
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

  const bool joint = opt.weak_kind == WeakKind::joint;
  const int J = joint ? opt.joint_bins : 0, C = joint ? J * J : B;  // cells per learner
  if (joint && (J < 2 || J > std::min(B, 16))) throw InputError("", "boost.joint_bins", "must be in 2..min(bins, 16)");
  if (opt.joint_candidates < 0) throw InputError("", "boost.joint_candidates", "must be 0 (all) or positive");
  // Coarse joint code of each B-bin code, as inference computes it.
  std::uint8_t coarse[256] = {};
  for (int c = 0; c < B; ++c) coarse[c] = std::uint8_t(joint ? joint_code(c, B, J) : c);
  std::vector<std::uint8_t> row(joint ? std::size_t(N) : 0);  // a * J of the round's first dimension
  std::vector<int> partners;
  std::vector<double> z2(joint ? std::size_t(D) : 0), W2_all(joint ? std::size_t(D) * 2 * C : 0);
  const int threads = std::max(1, opt.threads);
  std::vector<int> all_dims(static_cast<std::size_t>(D));
  std::iota(all_dims.begin(), all_dims.end(), 0);

  BoostResult res;
  BoostedModel& m = res.model;
  m.hog = hog;
  m.kind = opt.weak_kind;
  m.bins = B;
  m.joint_bins = J;
  std::vector<std::uint8_t> cell(static_cast<std::size_t>(N));  // each sample's cell of the chosen learner
  for (int t = 0; t < opt.weak; ++t) {
    weigh_dimensions(all_dims, codes.data(), N, w.data(), P, B, 0, eps, opt.smoothing,
                     [](const std::uint8_t* c, int i) { return c[i]; }, W_all.data(), z.data(), threads);
    int best = 0;
    for (int d = 1; d < D; ++d)
      if (z[std::size_t(d)] < z[std::size_t(best)]) best = d;  // strict: ties keep the lowest index
    const std::uint8_t* code = codes.data() + std::size_t(best) * N;
    BoostRound round{best, -1, z[std::size_t(best)], z[std::size_t(best)], 0};
    m.feature.push_back(best);
    m.lo.push_back(q.lo[std::size_t(best)]);
    m.inv_width.push_back(q.inv_width[std::size_t(best)]);
    std::vector<double> conf(static_cast<std::size_t>(C));
    if (!joint) {
      bin_confidences(W_all.data() + std::size_t(best) * 2 * B, B, eps, opt.smoothing, conf.data());
      std::copy(code, code + N, cell.begin());
    } else {
      // Second pass: the best partner of `best` (candidates in dimension
      // order, so ties keep the lowest index).
      partners.clear();
      if (opt.joint_candidates == 0 || opt.joint_candidates >= D - 1) {
        for (int d = 0; d < D; ++d)
          if (d != best) partners.push_back(d);
      } else {
        std::vector<int> by_z(static_cast<std::size_t>(D));
        std::iota(by_z.begin(), by_z.end(), 0);
        auto less = [&](int a, int b) { return z[std::size_t(a)] < z[std::size_t(b)] || (z[std::size_t(a)] == z[std::size_t(b)] && a < b); };
        std::partial_sort(by_z.begin(), by_z.begin() + opt.joint_candidates + 1, by_z.end(), less);
        for (int k = 0; k <= opt.joint_candidates; ++k)
          if (by_z[std::size_t(k)] != best && int(partners.size()) < opt.joint_candidates) partners.push_back(by_z[std::size_t(k)]);
        std::sort(partners.begin(), partners.end());
      }
      for (int i = 0; i < N; ++i) row[std::size_t(i)] = std::uint8_t(coarse[code[i]] * J);
      const std::uint8_t* r = row.data();
      if (J == B)  // no coarsening: skip the table
        weigh_dimensions(partners, codes.data(), N, w.data(), P, C, J, eps, opt.smoothing,
                         [&](const std::uint8_t* c, int i) { return r[i] + c[i]; }, W2_all.data(), z2.data(), threads);
      else
        weigh_dimensions(partners, codes.data(), N, w.data(), P, C, J, eps, opt.smoothing,
                         [&](const std::uint8_t* c, int i) { return r[i] + coarse[c[i]]; }, W2_all.data(), z2.data(),
                         threads);
      int best2 = partners.front();
      for (int d : partners)
        if (z2[std::size_t(d)] < z2[std::size_t(best2)]) best2 = d;
      joint_confidences(W2_all.data() + std::size_t(best2) * 2 * C, J, eps, opt.smoothing, conf.data());
      const std::uint8_t* code2 = codes.data() + std::size_t(best2) * N;
      for (int i = 0; i < N; ++i) cell[std::size_t(i)] = std::uint8_t(row[std::size_t(i)] + coarse[code2[i]]);
      m.feature2.push_back(best2);
      m.lo2.push_back(q.lo[std::size_t(best2)]);
      m.inv_width2.push_back(q.inv_width[std::size_t(best2)]);
      round.feature2 = best2;
      round.z = z2[std::size_t(best2)];
    }
    std::vector<float> h(static_cast<std::size_t>(C));
    for (int j = 0; j < C; ++j) h[std::size_t(j)] = float(opt.shrinkage * conf[std::size_t(j)]);
    m.outputs.insert(m.outputs.end(), h.begin(), h.end());

    // Reweight with the stored (float) outputs, exactly what inference uses.
    std::vector<float> up(static_cast<std::size_t>(C)), down(static_cast<std::size_t>(C));
    for (int j = 0; j < C; ++j) {
      up[std::size_t(j)] = float(std::exp(-double(h[std::size_t(j)])));
      down[std::size_t(j)] = float(std::exp(double(h[std::size_t(j)])));
    }
    double sum = 0;
    std::size_t wrong = 0;
    for (int i = 0; i < N; ++i) {
      const int j = cell[std::size_t(i)];
      const bool pos = i < P;
      w[std::size_t(i)] *= pos ? up[std::size_t(j)] : down[std::size_t(j)];
      sum += w[std::size_t(i)];
      F[std::size_t(i)] += h[std::size_t(j)];
      wrong += pos ? (F[std::size_t(i)] <= 0) : (F[std::size_t(i)] > 0);
    }
    if (!(sum > 0) || !std::isfinite(sum)) throw RuntimeError("boosting weights degenerated at round " + std::to_string(t));
    const float inv = float(1.0 / sum);
    for (float& v : w) v *= inv;
    round.train_error = double(wrong) / N;
    res.rounds.push_back(round);
    if (on_round) on_round(t);
  }
  m.training_samples = N;
  m.metrics["train_error"] = res.rounds.back().train_error;
  return res;
}

}  // namespace tagalong
