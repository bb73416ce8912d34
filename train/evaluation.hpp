#pragma once
// Binary classifier metrics from scores (higher = more pedestrian-like):
// accuracy at threshold 0 (positive iff score > 0), equal error rate, detection
// rate at 1 % and 5 % false positives, ROC points, ROC CSV and PNG.
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace tagalong {

struct RocPoint {
  double threshold, fpr, tpr;
};

struct BinaryMetrics {
  double accuracy = 0, eer = 0, dr_at_fpr_001 = 0, dr_at_fpr_005 = 0;
  double auc = 0;  // area under the ROC polyline = P(score of a positive > a negative's), ties half
  std::size_t n = 0, positives = 0;
  nlohmann::json to_json() const;  // keys accuracy, eer, auc, dr_at_fpr_0.01, dr_at_fpr_0.05, n
};

// One point per distinct score (descending thresholds), starting at (0, 0)
// and ending at (1, 1). InputError on empty or one-class data or NaN scores.
std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<std::int8_t>& labels);
// EER: where FPR = FNR on the ROC polyline (linear interpolation). DR at FPR
// a: the highest TPR among thresholds whose FPR <= a.
BinaryMetrics binary_metrics(const std::vector<double>& scores, const std::vector<std::int8_t>& labels);

void write_roc_csv(const std::string& path, const std::vector<RocPoint>& roc);
struct RocCurveToDraw {
  std::string name;
  std::vector<RocPoint> roc;
};
// ROC plot (FPR on a log axis from 1e-4, as is usual for Daimler) drawn with OpenCV.
void write_roc_png(const std::string& path, const std::vector<RocCurveToDraw>& curves, const std::string& title);

}  // namespace tagalong
