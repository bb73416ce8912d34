#include "train/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong {

nlohmann::json BinaryMetrics::to_json() const {
  return {{"accuracy", accuracy}, {"eer", eer}, {"auc", auc}, {"dr_at_fpr_0.01", dr_at_fpr_001}, {"dr_at_fpr_0.05", dr_at_fpr_005}, {"n", n}};
}

std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<std::int8_t>& labels) {
  if (scores.size() != labels.size()) throw InputError("", "scores", "score and label counts differ");
  if (scores.empty()) throw InputError("", "scores", "no test samples");
  for (double s : scores)
    if (std::isnan(s)) throw InputError("", "scores", "NaN score");
  const std::size_t P = std::size_t(std::count(labels.begin(), labels.end(), std::int8_t(1)));
  const std::size_t N = scores.size() - P;
  if (P == 0 || N == 0) throw InputError("", "labels", "test set needs both pedestrians and non-pedestrians");
  std::vector<std::size_t> idx(scores.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  std::vector<RocPoint> roc{{INFINITY, 0, 0}};
  std::size_t tp = 0, fp = 0;
  for (std::size_t k = 0; k < idx.size();) {
    const double s = scores[idx[k]];
    for (; k < idx.size() && scores[idx[k]] == s; ++k) (labels[idx[k]] > 0 ? tp : fp)++;
    roc.push_back({s, double(fp) / N, double(tp) / P});
  }
  return roc;
}

BinaryMetrics binary_metrics(const std::vector<double>& scores, const std::vector<std::int8_t>& labels) {
  const std::vector<RocPoint> roc = roc_curve(scores, labels);
  BinaryMetrics m;
  m.n = scores.size();
  m.positives = std::size_t(std::count(labels.begin(), labels.end(), std::int8_t(1)));
  std::size_t right = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) right += (scores[i] > 0) == (labels[i] > 0);
  m.accuracy = double(right) / m.n;
  // FNR - FPR goes from 1 to -1 along the curve; find the crossing.
  m.eer = 0.5;
  for (std::size_t k = 1; k < roc.size(); ++k) {
    const double g0 = (1 - roc[k - 1].tpr) - roc[k - 1].fpr, g1 = (1 - roc[k].tpr) - roc[k].fpr;
    if (g1 <= 0) {
      const double t = g0 > g1 ? g0 / (g0 - g1) : 0;
      m.eer = roc[k - 1].fpr + t * (roc[k].fpr - roc[k - 1].fpr);
      break;
    }
  }
  // Trapezoids: a run of tied scores is a diagonal step, i.e. half credit.
  for (std::size_t k = 1; k < roc.size(); ++k)
    m.auc += (roc[k].fpr - roc[k - 1].fpr) * 0.5 * (roc[k].tpr + roc[k - 1].tpr);
  for (const RocPoint& p : roc) {
    if (p.fpr <= 0.01) m.dr_at_fpr_001 = std::max(m.dr_at_fpr_001, p.tpr);
    if (p.fpr <= 0.05) m.dr_at_fpr_005 = std::max(m.dr_at_fpr_005, p.tpr);
  }
  return m;
}

void write_roc_csv(const std::string& path, const std::vector<RocPoint>& roc) {
  std::ofstream f(path);
  f << "threshold,fpr,tpr\n";
  f.precision(9);
  for (const RocPoint& p : roc) f << p.threshold << "," << p.fpr << "," << p.tpr << "\n";
  if (!f) throw RuntimeError("cannot write " + path);
}

void write_roc_png(const std::string& path, const std::vector<RocCurveToDraw>& curves, const std::string& title) {
  const int W = 640, H = 480, L = 70, R = 20, T = 40, Bm = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double lmin = -4;  // log10 FPR axis from 1e-4 to 1
  auto px = [&](double fpr, double tpr) {
    const double lx = std::log10(std::max(fpr, 1e-4));
    return cv::Point(int(L + (lx - lmin) / -lmin * (W - L - R)), int(H - Bm - tpr * (H - T - Bm)));
  };
  for (int e = -4; e <= 0; ++e) {
    cv::line(img, px(std::pow(10, e), 0), px(std::pow(10, e), 1), cv::Scalar(220, 220, 220));
    cv::putText(img, "1e" + std::to_string(e), px(std::pow(10, e), 0) + cv::Point(-14, 18), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0));
  }
  for (int k = 0; k <= 10; k += 2) {
    cv::line(img, px(1e-4, k / 10.0), px(1, k / 10.0), cv::Scalar(220, 220, 220));
    cv::putText(img, cv::format("%.1f", k / 10.0), px(1e-4, k / 10.0) + cv::Point(-34, 4), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0));
  }
  cv::rectangle(img, px(1e-4, 1), px(1, 0), cv::Scalar(0, 0, 0));
  cv::putText(img, "false positive rate", cv::Point(W / 2 - 60, H - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(img, "detection rate", cv::Point(5, T - 10), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(img, title, cv::Point(L + 100, T - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  const cv::Scalar colours[] = {{200, 0, 0}, {0, 0, 200}, {0, 150, 0}, {150, 0, 150}};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar col = colours[c % 4];
    std::vector<cv::Point> pts;
    for (const RocPoint& p : curves[c].roc) pts.push_back(px(p.fpr, p.tpr));
    cv::polylines(img, pts, false, col, 2, cv::LINE_AA);
    cv::putText(img, curves[c].name, px(2e-4, 0.95 - 0.07 * double(c)), cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw RuntimeError("cannot write " + path);
}

}  // namespace tagalong
