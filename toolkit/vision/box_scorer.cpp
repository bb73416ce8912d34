#include "vision/box_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong {

BoxScorer::BoxScorer(std::shared_ptr<const BoostedModel> model) : model_(std::move(model)) {
  if (!model_) throw RuntimeError("BoxScorer: no model");
  model_->validate();
  const HogParams& p = model_->hog;
  votes_ = hog_detail::block_votes(p);
  const int bhs = p.block_hist_size(), nby = p.blocks_per_window().height;
  // Descriptor layout (hog.hpp): block b = bx * nby + by, then bhs values.
  std::map<int, int> slot;  // descriptor block -> used-block slot
  auto offset_of = [&](int dim) {
    const int b = dim / bhs;
    auto it = slot.find(b);
    if (it == slot.end()) {
      it = slot.emplace(b, int(block_xy_.size())).first;
      block_xy_.emplace_back((b / nby) * p.block_stride.width, (b % nby) * p.block_stride.height);
    }
    return std::size_t(it->second) * bhs + std::size_t(dim % bhs);
  };
  for (int t = 0; t < model_->weak_count(); ++t) {
    learner_ofs_.push_back(offset_of(model_->feature[std::size_t(t)]));
    if (model_->joint()) learner_ofs2_.push_back(offset_of(model_->feature2[std::size_t(t)]));
  }
  blocks_.assign(block_xy_.size() * std::size_t(bhs), 0.f);
}

double BoxScorer::score_window(const cv::Mat& w) {
  const HogParams& p = model_->hog;
  if (w.size() != p.window || w.type() != CV_8UC1)
    throw InputError("", "window", "expected an 8-bit grey image of the HOG window size");
  hog_detail::orientation_votes(w, p, ov_);
  const int bhs = p.block_hist_size();
  for (std::size_t k = 0; k < block_xy_.size(); ++k)
    hog_detail::block_histogram(ov_, votes_, block_xy_[k].x, block_xy_[k].y, p, blocks_.data() + k * bhs);
  double h = 0;  // same order as BoostedModel::score
  if (model_->joint())
    for (int t = 0; t < model_->weak_count(); ++t)
      h += model_->weak_output(t, blocks_[learner_ofs_[std::size_t(t)]], blocks_[learner_ofs2_[std::size_t(t)]]);
  else
    for (int t = 0; t < model_->weak_count(); ++t) h += model_->weak_output(t, blocks_[learner_ofs_[std::size_t(t)]]);
  return h;
}

std::vector<double> BoxScorer::score(const cv::Mat& frame, const std::vector<cv::Rect>& boxes) {
  std::vector<double> out(boxes.size(), 0.0);
  if (keep_windows_) windows_.assign(boxes.size(), cv::Mat());
  if (boxes.empty()) return out;
  if (frame.empty() || frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3))
    throw InputError("", "image", "expected an 8-bit grey or BGR frame");
  const cv::Size win = model_->hog.window;
  const cv::Rect frame_rect(0, 0, frame.cols, frame.rows);
  // Union of the boxes that are area-averaged (at least window-sized and
  // touching the frame); the others take the resize path.
  cv::Rect u;
  std::vector<char> fast(boxes.size(), 0);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const cv::Rect& b = boxes[i];
    if (b.width < win.width || b.height < win.height || (b & frame_rect).area() == 0) continue;
    fast[i] = 1;
    u = u.area() == 0 ? b : (u | b);
  }
  if (u.area() > 0) {
    // Grey over the union inside the frame, edges replicated out to the union.
    const cv::Rect in = u & frame_rect;
    if (frame.channels() == 3) cv::cvtColor(frame(in), grey_, cv::COLOR_BGR2GRAY);
    else grey_ = frame(in);
    cv::copyMakeBorder(grey_, padded_, in.y - u.y, u.br().y - in.br().y, in.x - u.x, u.br().x - in.br().x,
                       cv::BORDER_REPLICATE);
    cv::integral(padded_, integral_, CV_32S);
  }
  window_.create(win, CV_8UC1);
  std::vector<double> xs(std::size_t(win.width) + 1), ys(std::size_t(win.height) + 1);
  std::vector<double> F((std::size_t(win.width) + 1) * (std::size_t(win.height) + 1));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const cv::Rect& b = boxes[i];
    if (!fast[i]) {
      // A box smaller than the window (upsampled) or outside the frame: as
      // score_region's resize path (InputError when wholly outside).
      const cv::Rect in = b & frame_rect;
      if (in.area() == 0) throw InputError("", "region", "box lies outside the frame");
      out[i] = score_region(*model_, frame(in), b - in.tl());
      continue;
    }
    const double sx = double(b.width) / win.width, sy = double(b.height) / win.height;
    for (int j = 0; j <= win.width; ++j) xs[std::size_t(j)] = (b.x - u.x) + j * sx;
    for (int k = 0; k <= win.height; ++k) ys[std::size_t(k)] = (b.y - u.y) + k * sy;
    // F(x, y): area integral of the image over [0, x) x [0, y), bilinear in
    // the integral image (exact for a piecewise-constant image).
    const int iw = integral_.cols, ih = integral_.rows;
    for (int k = 0; k <= win.height; ++k) {
      const double y = ys[std::size_t(k)];
      const int y0 = std::min(int(y), ih - 2);
      const double fy = y - y0;
      const int* r0 = integral_.ptr<int>(y0);
      const int* r1 = integral_.ptr<int>(y0 + 1);
      for (int j = 0; j <= win.width; ++j) {
        const double x = xs[std::size_t(j)];
        const int x0 = std::min(int(x), iw - 2);
        const double fx = x - x0;
        const double top = r0[x0] + fx * (r0[x0 + 1] - r0[x0]);
        const double bot = r1[x0] + fx * (r1[x0 + 1] - r1[x0]);
        F[std::size_t(k) * (win.width + 1) + j] = top + fy * (bot - top);
      }
    }
    const double inv_area = 1.0 / (sx * sy);
    for (int k = 0; k < win.height; ++k) {
      std::uint8_t* row = window_.ptr<std::uint8_t>(k);
      const double* f0 = &F[std::size_t(k) * (win.width + 1)];
      const double* f1 = f0 + (win.width + 1);
      for (int j = 0; j < win.width; ++j)
        row[j] = cv::saturate_cast<std::uint8_t>((f1[j + 1] - f1[j] - f0[j + 1] + f0[j]) * inv_area);
    }
    if (keep_windows_) windows_[i] = window_.clone();
    out[i] = score_window(window_);
  }
  return out;
}

}  // namespace tagalong
