#include "train/features.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {

FeatureMatrix hog_features(const std::vector<cv::Mat>& crops, const HogParams& hog, int threads) {
  hog.validate();
  FeatureMatrix f;
  f.rows = int(crops.size());
  f.dims = hog.descriptor_size();
  f.values.resize(std::size_t(f.rows) * f.dims);
  std::string error;
#pragma omp parallel for schedule(dynamic, 64) num_threads(std::max(1, threads))
  for (int i = 0; i < f.rows; ++i) {
    try {
      const std::vector<float> d = hog_descriptor(crops[std::size_t(i)], hog);
      std::copy(d.begin(), d.end(), f.values.begin() + long(std::size_t(i) * f.dims));
    } catch (const std::exception& e) {
#pragma omp critical
      if (error.empty()) error = "crop " + std::to_string(i) + ": " + e.what();
    }
  }
  if (!error.empty()) throw InputError("", "crops", error);
  return f;
}

QuantisedFeatures quantise_features(const FeatureMatrix& f, int bins, int threads, double range_quantile) {
  if (bins < 2 || bins > 256) throw InputError("", "boost.bins", "must be in 2..256, got " + std::to_string(bins));
  if (!(range_quantile >= 0 && range_quantile < 0.5)) throw InputError("", "boost.range_quantile", "must be in [0, 0.5)");
  if (f.rows == 0) throw InputError("", "samples", "no training samples");
  QuantisedFeatures q;
  q.samples = f.rows;
  q.dims = f.dims;
  q.bins = bins;
  q.lo.assign(std::size_t(f.dims), 0.f);
  q.inv_width.assign(std::size_t(f.dims), 1.f);
  q.codes.resize(std::size_t(f.dims) * f.rows);
  // Range per dimension (rows are contiguous, so scan rows and keep per-dim
  // minima and maxima).
  std::vector<float> mn(std::size_t(f.dims), INFINITY), mx(std::size_t(f.dims), -INFINITY);
  for (int i = 0; i < f.rows; ++i) {
    const float* r = f.row(i);
    for (int d = 0; d < f.dims; ++d) {
      if (!std::isfinite(r[d])) throw InputError("", "features", "non-finite HOG value in sample " + std::to_string(i));
      mn[std::size_t(d)] = std::min(mn[std::size_t(d)], r[d]);
      mx[std::size_t(d)] = std::max(mx[std::size_t(d)], r[d]);
    }
  }
  if (range_quantile > 0) {
    // Quantiles by selection on each dimension's column (order statistics:
    // independent of the thread count).
    const std::size_t n = std::size_t(f.rows);
    const std::size_t k_lo = std::size_t(range_quantile * double(n - 1)), k_hi = n - 1 - k_lo;
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads))
    for (int d = 0; d < f.dims; ++d) {
      std::vector<float> col(n);
      for (std::size_t i = 0; i < n; ++i) col[i] = f.values[i * std::size_t(f.dims) + std::size_t(d)];
      std::nth_element(col.begin(), col.begin() + long(k_lo), col.end());
      const float a = col[k_lo];
      std::nth_element(col.begin(), col.begin() + long(k_hi), col.end());
      const float b = col[k_hi];
      // Keep the full range where the quantiles collapse (a mostly constant dimension).
      if (b > a) {
        mn[std::size_t(d)] = a;
        mx[std::size_t(d)] = b;
      }
    }
  }
  for (int d = 0; d < f.dims; ++d) {
    q.lo[std::size_t(d)] = mn[std::size_t(d)];
    const float range = mx[std::size_t(d)] - mn[std::size_t(d)];
    q.inv_width[std::size_t(d)] = range > 0 ? float(bins) / range : 1.f;
  }
  // Transpose while quantising, in blocks of rows so reads stay in cache.
  constexpr int kRowBlock = 256;
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads))
  for (int d0 = 0; d0 < f.dims; d0 += 32) {
    const int d1 = std::min(f.dims, d0 + 32);
    for (int i0 = 0; i0 < f.rows; i0 += kRowBlock) {
      const int i1 = std::min(f.rows, i0 + kRowBlock);
      for (int i = i0; i < i1; ++i) {
        const float* r = f.row(i);
        for (int d = d0; d < d1; ++d)
          q.codes[std::size_t(d) * f.rows + i] =
              std::uint8_t(quantise(r[d], q.lo[std::size_t(d)], q.inv_width[std::size_t(d)], bins));
      }
    }
  }
  return q;
}

}  // namespace tagalong
