#pragma once
// HOG descriptors of many crops, and their quantisation into B bins per
// dimension (once, before boosting).
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

#include "vision/hog.hpp"

namespace tagalong {

// Row-major samples x dims matrix of HOG descriptors.
struct FeatureMatrix {
  int rows = 0, dims = 0;
  std::vector<float> values;
  const float* row(int i) const { return values.data() + std::size_t(i) * dims; }
};

// Descriptors of window-sized crops, OpenMP across crops (the result does not
// depend on the thread count).
FeatureMatrix hog_features(const std::vector<cv::Mat>& crops, const HogParams& hog, int threads);

// Codes of every sample, stored dimension-major (dims x samples) so that a
// boosting round scans each dimension contiguously.
struct QuantisedFeatures {
  int samples = 0, dims = 0, bins = 0;
  std::vector<float> lo, inv_width;   // per dimension (the model keeps the chosen ones)
  std::vector<std::uint8_t> codes;    // dims x samples
  const std::uint8_t* dim(int d) const { return codes.data() + std::size_t(d) * samples; }
};

// Bin edges per dimension: equal width between the training minimum and
// maximum, or with range_quantile q > 0 between the q and 1-q quantiles (the
// values beyond go to the end bins), so that a few outliers do not leave
// most bins empty. A constant dimension gets one bin holding everything.
// bins in 2..256.
QuantisedFeatures quantise_features(const FeatureMatrix& f, int bins, int threads, double range_quantile = 0);

}  // namespace tagalong
