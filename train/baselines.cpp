#include "train/baselines.hpp"

#include <opencv2/ml.hpp>

#include "core/error.hpp"

namespace tagalong {
namespace {

cv::Mat as_mat(const FeatureMatrix& f) {
  return cv::Mat(f.rows, f.dims, CV_32F, const_cast<float*>(f.values.data()));
}

cv::Ptr<cv::ml::TrainData> train_data(const FeatureMatrix& f, const std::vector<std::int8_t>& labels) {
  if (f.rows == 0 || int(labels.size()) != f.rows) throw InputError("", "samples", "no samples or label count mismatch");
  cv::Mat y(f.rows, 1, CV_32S);
  for (int i = 0; i < f.rows; ++i) y.at<int>(i) = labels[std::size_t(i)] > 0 ? 1 : -1;
  return cv::ml::TrainData::create(as_mat(f), cv::ml::ROW_SAMPLE, y);
}

// OpenCV's raw outputs have a class-order-dependent sign; orient them so that
// pedestrians score higher, using the training data's class means.
double orientation(const std::vector<double>& raw, const std::vector<std::int8_t>& labels) {
  double pos = 0, neg = 0;
  std::size_t np = 0, nn = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) (labels[i] > 0 ? (pos += raw[i], ++np) : (neg += raw[i], ++nn));
  return (np ? pos / double(np) : 0) >= (nn ? neg / double(nn) : 0) ? 1.0 : -1.0;
}

class CvBoostModel : public ScoreModel {
 public:
  cv::Ptr<cv::ml::Boost> boost;
  double sign = 1;
  std::vector<double> raw(const FeatureMatrix& f) const {
    cv::Mat out;
    boost->predict(as_mat(f), out, cv::ml::StatModel::RAW_OUTPUT);
    std::vector<double> s(static_cast<std::size_t>(f.rows));
    for (int i = 0; i < f.rows; ++i) s[std::size_t(i)] = out.at<float>(i);
    return s;
  }
  std::vector<double> scores(const FeatureMatrix& f) const override {
    std::vector<double> s = raw(f);
    for (double& v : s) v *= sign;
    return s;
  }
};

class LinearSvmModel : public ScoreModel {
 public:
  std::vector<double> w;
  double rho = 0, sign = 1;
  std::vector<double> raw(const FeatureMatrix& f) const {
    std::vector<double> s(static_cast<std::size_t>(f.rows));
    for (int i = 0; i < f.rows; ++i) {
      const float* x = f.row(i);
      double v = -rho;
      for (int d = 0; d < f.dims; ++d) v += w[std::size_t(d)] * x[d];
      s[std::size_t(i)] = v;
    }
    return s;
  }
  std::vector<double> scores(const FeatureMatrix& f) const override {
    std::vector<double> s = raw(f);
    for (double& v : s) v *= sign;
    return s;
  }
};

}  // namespace

std::unique_ptr<ScoreModel> train_cv_boost_real(const FeatureMatrix& f, const std::vector<std::int8_t>& labels, int weak) {
  auto m = std::make_unique<CvBoostModel>();
  m->boost = cv::ml::Boost::create();
  m->boost->setBoostType(cv::ml::Boost::REAL);
  m->boost->setWeakCount(weak);
  m->boost->setMaxDepth(1);
  m->boost->setCVFolds(0);
  m->boost->setUseSurrogates(false);
  if (!m->boost->train(train_data(f, labels))) throw RuntimeError("cv::ml::Boost training failed");
  m->sign = orientation(m->raw(f), labels);
  return m;
}

std::unique_ptr<ScoreModel> train_linear_svm(const FeatureMatrix& f, const std::vector<std::int8_t>& labels, double C) {
  auto svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::LINEAR);
  svm->setC(C);
  svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-3));
  if (!svm->train(train_data(f, labels))) throw RuntimeError("cv::ml::SVM training failed");
  auto m = std::make_unique<LinearSvmModel>();
  // A linear SVM keeps one compressed support vector: the weight vector.
  const cv::Mat sv = svm->getSupportVectors();
  cv::Mat alpha, idx;
  m->rho = svm->getDecisionFunction(0, alpha, idx);
  if (sv.rows != 1 || sv.cols != f.dims) throw RuntimeError("unexpected linear SVM support vector shape");
  m->w.resize(std::size_t(f.dims));
  const double a = alpha.empty() ? 1.0 : alpha.at<double>(0);
  for (int d = 0; d < f.dims; ++d) m->w[std::size_t(d)] = a * sv.at<float>(0, d);
  m->sign = orientation(m->raw(f), labels);
  return m;
}

}  // namespace tagalong
