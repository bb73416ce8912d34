#pragma once
// The baselines of the issue, trained on the identical HOG features:
// OpenCV's cv::ml::Boost (REAL, depth-1 trees) and a linear SVM (cv::ml::SVM).
#include <cstdint>
#include <memory>
#include <vector>

#include "train/features.hpp"

namespace tagalong {

class ScoreModel {
 public:
  virtual ~ScoreModel() = default;
  // Higher = more pedestrian-like, threshold 0.
  virtual std::vector<double> scores(const FeatureMatrix& f) const = 0;
};

std::unique_ptr<ScoreModel> train_cv_boost_real(const FeatureMatrix& f, const std::vector<std::int8_t>& labels, int weak);
// C = 0.01 (our choice: HOG descriptors have unit-norm blocks, so the data is
// far from separable and a small C converges quickly); LINEAR kernel.
std::unique_ptr<ScoreModel> train_linear_svm(const FeatureMatrix& f, const std::vector<std::int8_t>& labels, double C = 0.01);

}  // namespace tagalong
