#include "vision/hog.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "vision/hog_detail.hpp"

namespace tagalong {
namespace {

cv::Size read_size(const ConfigReader& c, const std::string& key, cv::Size fallback) {
  if (!c.has(key)) return fallback;
  std::vector<int> v;
  c.get(key, v);
  if (v.size() != 2) c.fail(key, "expected [width, height]");
  return {v[0], v[1]};
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

cv::Mat to_grey(const cv::Mat& image) {
  if (image.empty()) throw InputError("", "image", "empty image");
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else if (image.channels() == 1) grey = image;
  else throw InputError("", "image", "unsupported channel count " + std::to_string(image.channels()));
  if (grey.depth() != CV_8U) throw InputError("", "image", "expected 8-bit pixels");
  return grey;
}

}  // namespace

namespace hog_detail {

std::vector<PixelVote> block_votes(const HogParams& p) {
  const int ncx = p.block.width / p.cell.width, ncy = p.block.height / p.cell.height;
  const float sigma = float(p.sigma());
  const float gscale = 1.f / (sigma * sigma * 2);
  std::vector<PixelVote> votes;
  for (int i = 0; i < p.block.height; ++i)
    for (int j = 0; j < p.block.width; ++j) {
      const float di = i - p.block.height * 0.5f, dj = j - p.block.width * 0.5f;
      const float g = std::exp(-(di * di + dj * dj) * gscale);
      const float fx = (j + 0.5f) / p.cell.width - 0.5f, fy = (i + 0.5f) / p.cell.height - 0.5f;
      const int cx0 = int(std::floor(fx)), cy0 = int(std::floor(fy));
      const float ax = fx - cx0, ay = fy - cy0;
      PixelVote v;
      v.dy = i;
      v.dx = j;
      for (int k = 0; k < 4; ++k) {
        const int cx = cx0 + (k & 1), cy = cy0 + (k >> 1);
        if (cx < 0 || cy < 0 || cx >= ncx || cy >= ncy) continue;
        const float wx = (k & 1) ? ax : 1.f - ax, wy = (k >> 1) ? ay : 1.f - ay;
        v.hist_ofs[v.n] = (cx * ncy + cy) * p.bins;
        v.weight[v.n] = g * wx * wy;
        ++v.n;
      }
      votes.push_back(v);
    }
  return votes;
}

// cv::HOGDescriptor's L2-Hys: L2 with a 0.1-per-element regulariser, clip,
// renormalise.
void l2hys(float* h, int n, float clip) {
  float sum = 0;
  for (int i = 0; i < n; ++i) sum += h[i] * h[i];
  float scale = 1.f / (std::sqrt(sum) + n * 0.1f);
  sum = 0;
  for (int i = 0; i < n; ++i) {
    h[i] = std::min(h[i] * scale, clip);
    sum += h[i] * h[i];
  }
  scale = 1.f / (std::sqrt(sum) + 1e-3f);
  for (int i = 0; i < n; ++i) h[i] *= scale;
}

void orientation_votes(const cv::Mat& grey, const HogParams& p, OrientationVotes& o) {
  // Gradients as cv::HOGDescriptor: centred differences with reflect-101
  // borders, optional sqrt gamma, magnitude split linearly between the two
  // nearest orientation bins.
  grey.convertTo(o.f, CV_32F);
  if (p.gamma_correction) cv::sqrt(o.f, o.f);
  cv::copyMakeBorder(o.f, o.padded, 1, 1, 1, 1, cv::BORDER_REFLECT_101);
  const int W = grey.cols, H = grey.rows;
  o.width = W;
  o.height = H;
  o.dx.create(H, W, CV_32F);
  o.dy.create(H, W, CV_32F);
  for (int y = 0; y < H; ++y) {
    const float* up = o.padded.ptr<float>(y);
    const float* mid = o.padded.ptr<float>(y + 1);
    const float* dn = o.padded.ptr<float>(y + 2);
    float* gx = o.dx.ptr<float>(y);
    float* gy = o.dy.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      gx[x] = mid[x + 2] - mid[x];
      gy[x] = dn[x + 1] - up[x + 1];
    }
  }
  cv::cartToPolar(o.dx, o.dy, o.mag, o.ang, false);  // OpenCV's own atan, so bins agree with cv::HOGDescriptor
  const int nb = p.bins;
  const float angle_scale = float(p.signed_gradient ? nb / (2 * CV_PI) : nb / CV_PI);
  const std::size_t n = std::size_t(W) * H;
  o.m0.resize(n);
  o.m1.resize(n);
  o.b0.resize(n);
  o.b1.resize(n);
  for (int y = 0; y < H; ++y) {
    const float* mp = o.mag.ptr<float>(y);
    const float* ap = o.ang.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      const float a = ap[x] * angle_scale - 0.5f;
      int h = int(std::floor(a));
      const float t = a - h;
      const std::size_t i = std::size_t(y) * W + x;
      o.m0[i] = mp[x] * (1.f - t);
      o.m1[i] = mp[x] * t;
      h = ((h % nb) + nb) % nb;
      o.b0[i] = std::uint8_t(h);
      o.b1[i] = std::uint8_t(h + 1 < nb ? h + 1 : 0);
    }
  }
}

void block_histogram(const OrientationVotes& o, const std::vector<PixelVote>& votes, int x0, int y0,
                     const HogParams& p, float* h) {
  const int bhs = p.block_hist_size();
  std::fill(h, h + bhs, 0.f);
  const int W = o.width;
  for (const PixelVote& v : votes) {
    const std::size_t i = std::size_t(y0 + v.dy) * W + (x0 + v.dx);
    const float a0 = o.m0[i], a1 = o.m1[i];
    const int h0 = o.b0[i], h1 = o.b1[i];
    for (int k = 0; k < v.n; ++k) {
      float* c = h + v.hist_ofs[k];
      c[h0] += a0 * v.weight[k];
      c[h1] += a1 * v.weight[k];
    }
  }
  l2hys(h, bhs, float(p.l2hys_clip));
}

}  // namespace hog_detail

namespace {
using namespace hog_detail;
}  // namespace

HogParams HogParams::from_yaml(const ConfigReader& c) {
  c.allow_only({"window", "block", "block_stride", "cell", "bins", "l2hys_clip", "win_sigma",
                "gamma_correction", "signed_gradient"});
  HogParams p;
  p.window = read_size(c, "window", p.window);
  p.block = read_size(c, "block", p.block);
  p.block_stride = read_size(c, "block_stride", p.block_stride);
  p.cell = read_size(c, "cell", p.cell);
  c.get("bins", p.bins);
  c.get("l2hys_clip", p.l2hys_clip);
  c.get("win_sigma", p.win_sigma);
  c.get("gamma_correction", p.gamma_correction);
  c.get("signed_gradient", p.signed_gradient);
  p.validate(c.file());
  return p;
}

void HogParams::validate(const std::string& file) const {
  auto bad = [&](const std::string& field, const std::string& what) { throw InputError(file, "hog." + field, what); };
  auto positive = [&](cv::Size s, const char* f) {
    if (s.width <= 0 || s.height <= 0) bad(f, "must be positive, got " + size_text(s));
  };
  positive(window, "window");
  positive(block, "block");
  positive(block_stride, "block_stride");
  positive(cell, "cell");
  if (bins < 1 || bins > 255) bad("bins", "must be in 1..255, got " + std::to_string(bins));
  if (!(std::isfinite(l2hys_clip) && l2hys_clip > 0)) bad("l2hys_clip", "must be a positive number");
  if (!std::isfinite(win_sigma)) bad("win_sigma", "must be finite");
  if (block.width % cell.width || block.height % cell.height)
    bad("cell", "cells " + size_text(cell) + " do not tile the block " + size_text(block));
  if (block.width > window.width || block.height > window.height)
    bad("block", "block " + size_text(block) + " larger than the window " + size_text(window));
  if ((window.width - block.width) % block_stride.width || (window.height - block.height) % block_stride.height)
    bad("block_stride", "blocks " + size_text(block) + " at stride " + size_text(block_stride) +
                            " do not tile the window " + size_text(window));
}

std::string HogParams::difference(const HogParams& o) const {
  std::ostringstream d;
  auto cmp = [&](const char* name, const std::string& a, const std::string& b) {
    if (a != b) d << (d.tellp() > 0 ? ", " : "") << name << " " << a << " vs " << b;
  };
  cmp("window", size_text(window), size_text(o.window));
  cmp("block", size_text(block), size_text(o.block));
  cmp("block_stride", size_text(block_stride), size_text(o.block_stride));
  cmp("cell", size_text(cell), size_text(o.cell));
  cmp("bins", std::to_string(bins), std::to_string(o.bins));
  auto num = [](double v) { std::ostringstream s; s.precision(9); s << v; return s.str(); };
  cmp("l2hys_clip", num(l2hys_clip), num(o.l2hys_clip));
  cmp("win_sigma", num(sigma()), num(o.sigma()));
  cmp("gamma_correction", gamma_correction ? "true" : "false", o.gamma_correction ? "true" : "false");
  cmp("signed_gradient", signed_gradient ? "true" : "false", o.signed_gradient ? "true" : "false");
  return d.str();
}

HogLevel::HogLevel(const cv::Mat& image, const HogParams& params, double scale) : p_(params), scale_(scale) {
  p_.validate();
  const cv::Mat grey = to_grey(image);
  size_ = grey.size();
  bhs_ = p_.block_hist_size();
  step_ = {std::gcd(p_.block_stride.width, p_.cell.width), std::gcd(p_.block_stride.height, p_.cell.height)};
  stride_steps_ = {p_.block_stride.width / step_.width, p_.block_stride.height / step_.height};
  grid_ = {size_.width >= p_.block.width ? (size_.width - p_.block.width) / step_.width + 1 : 0,
           size_.height >= p_.block.height ? (size_.height - p_.block.height) / step_.height + 1 : 0};
  if (grid_.area() == 0) return;

  OrientationVotes o;
  orientation_votes(grey, p_, o);
  const std::vector<PixelVote> votes = block_votes(p_);
  blocks_.assign(std::size_t(grid_.area()) * bhs_, 0.f);
  for (int gy = 0; gy < grid_.height; ++gy)
    for (int gx = 0; gx < grid_.width; ++gx)
      block_histogram(o, votes, gx * step_.width, gy * step_.height, p_,
                      blocks_.data() + (std::size_t(gy) * grid_.width + gx) * bhs_);
}

cv::Size HogLevel::window_positions() const {
  const cv::Size nb = p_.blocks_per_window();
  const int need_x = (nb.width - 1) * stride_steps_.width + 1, need_y = (nb.height - 1) * stride_steps_.height + 1;
  return {std::max(0, grid_.width - need_x + 1), std::max(0, grid_.height - need_y + 1)};
}

bool HogLevel::window_fits(int gx, int gy) const {
  const cv::Size n = window_positions();
  return gx >= 0 && gy >= 0 && gx < n.width && gy < n.height;
}

std::size_t HogLevel::dimension_offset(int d) const {
  const int nby = p_.blocks_per_window().height;
  const int b = d / bhs_, k = d % bhs_;
  const int bx = b / nby, by = b % nby;
  return (std::size_t(by) * stride_steps_.height * grid_.width + std::size_t(bx) * stride_steps_.width) * bhs_ + k;
}

void HogLevel::descriptor(int gx, int gy, float* out) const {
  if (!window_fits(gx, gy))
    throw InputError("", "window", "grid position (" + std::to_string(gx) + ", " + std::to_string(gy) +
                                       ") does not fit a window in a " + size_text(size_) + " image");
  const cv::Size nb = p_.blocks_per_window();
  for (int bx = 0; bx < nb.width; ++bx)
    for (int by = 0; by < nb.height; ++by) {
      const float* src = block(gx + bx * stride_steps_.width, gy + by * stride_steps_.height);
      std::copy(src, src + bhs_, out + std::size_t(bx * nb.height + by) * bhs_);
    }
}

std::vector<float> HogLevel::descriptor(int gx, int gy) const {
  std::vector<float> out(static_cast<std::size_t>(p_.descriptor_size()));
  descriptor(gx, gy, out.data());
  return out;
}

HogImage::HogImage(const cv::Mat& frame, const HogParams& params, const HogImageOptions& opt) : p_(params) {
  p_.validate();
  grey_ = to_grey(frame);
  frame_size_ = grey_.size();
  const double win_h = p_.window.height;
  const double min_h = opt.min_region_height_px > 0 ? opt.min_region_height_px : win_h;
  const double max_h = opt.max_region_height_px > 0 ? opt.max_region_height_px : double(frame_size_.height);
  if (!(opt.scale_step > 1.0 && std::isfinite(opt.scale_step)))
    throw InputError("", "scale_step", "must be a finite number above 1");
  if (!(std::isfinite(min_h) && std::isfinite(max_h)) || max_h < min_h)
    throw InputError("", "max_region_height_px", "must be at least min_region_height_px");
  double s = win_h / min_h;
  const double s_min = win_h / max_h;
  for (int k = 0; k < 200; ++k, s /= opt.scale_step) {
    const cv::Size sz(int(std::lround(frame_size_.width * s)), int(std::lround(frame_size_.height * s)));
    if (sz.width < p_.window.width || sz.height < p_.window.height) break;
    cv::Mat level;
    if (std::abs(s - 1.0) < 1e-12) level = grey_;
    else cv::resize(grey_, level, sz, 0, 0, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    levels_.emplace_back(level, p_, s);
    if (s < s_min * (1 + 1e-9)) break;  // this level already serves the largest regions
  }
}

bool HogImage::place(const cv::Rect& region, Placement& out) const {
  if (levels_.empty() || region.height <= 0 || region.width <= 0) return false;
  const double target = double(p_.window.height) / region.height;
  int best = -1;
  double best_d = 0;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const double d = std::abs(std::log(levels_[k].scale() / target));
    if (best < 0 || d < best_d - 1e-12) best = int(k), best_d = d;
  }
  const HogLevel& L = levels_[std::size_t(best)];
  // Our levels serve regions within one scale step of the ones asked for;
  // farther off (a region much smaller or larger than the pyramid covers) the
  // window would not describe the region.
  if (best_d > std::log(1.5)) return false;
  const cv::Size n = L.window_positions();
  if (n.area() == 0) return false;
  const double s = L.scale();
  const double cx = (region.x + region.width * 0.5) * s, cy = (region.y + region.height * 0.5) * s;
  const cv::Size st = L.grid_step();
  out.level = best;
  out.gx = std::clamp(int(std::lround((cx - p_.window.width * 0.5) / st.width)), 0, n.width - 1);
  out.gy = std::clamp(int(std::lround((cy - p_.window.height * 0.5) / st.height)), 0, n.height - 1);
  return true;
}

std::vector<float> hog_descriptor(const cv::Mat& window_image, const HogParams& params) {
  if (window_image.size() != params.window)
    throw InputError("", "image", "size " + size_text(window_image.size()) + " is not the HOG window " +
                                      size_text(params.window));
  return HogLevel(window_image, params).descriptor(0, 0);
}

cv::Mat region_to_window(const cv::Mat& frame, const cv::Rect& region, const cv::Size& window) {
  const cv::Mat grey = to_grey(frame);
  if (region.width <= 0 || region.height <= 0)
    throw InputError("", "region", "empty region " + size_text(region.size()));
  const cv::Rect inside = region & cv::Rect(0, 0, grey.cols, grey.rows);
  if (inside.area() == 0) throw InputError("", "region", "region lies outside the " + size_text(grey.size()) + " frame");
  cv::Mat crop = grey(inside);
  if (inside != region) {
    cv::Mat padded;
    cv::copyMakeBorder(crop, padded, inside.y - region.y, region.br().y - inside.br().y, inside.x - region.x,
                       region.br().x - inside.br().x, cv::BORDER_REPLICATE);
    crop = padded;
  }
  cv::Mat out;
  const bool shrink = region.width > window.width || region.height > window.height;
  cv::resize(crop, out, window, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

std::vector<float> hog_descriptor_of_region(const cv::Mat& frame, const cv::Rect& region, const HogParams& params) {
  return hog_descriptor(region_to_window(frame, region, params.window), params);
}

}  // namespace tagalong
