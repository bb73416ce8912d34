#include "train/jitter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/rng.hpp"

namespace tagalong {

JitterOptions JitterOptions::from_yaml(const ConfigReader& c) {
  c.allow_only({"positive_copies", "negative_copies", "shift_x", "shift_y", "scale", "mirror", "border", "seed"});
  JitterOptions o;
  c.get("positive_copies", o.positive_copies);
  c.get("negative_copies", o.negative_copies);
  c.get("shift_x", o.shift_x);
  c.get("shift_y", o.shift_y);
  c.get("scale", o.scale);
  c.get("mirror", o.mirror);
  c.get("seed", o.seed);
  std::string border = o.border == cv::BORDER_REFLECT_101 ? "reflect" : "replicate";
  c.get("border", border);
  if (border == "replicate") o.border = cv::BORDER_REPLICATE;
  else if (border == "reflect") o.border = cv::BORDER_REFLECT_101;
  else c.fail("border", "must be replicate or reflect, got '" + border + "'");
  if (o.positive_copies < 0 || o.positive_copies > 16) c.fail("positive_copies", "must be in 0..16");
  if (o.negative_copies < 0 || o.negative_copies > 16) c.fail("negative_copies", "must be in 0..16");
  if (!(o.shift_x >= 0 && o.shift_x < 0.5)) c.fail("shift_x", "must be in [0, 0.5)");
  if (!(o.shift_y >= 0 && o.shift_y < 0.5)) c.fail("shift_y", "must be in [0, 0.5)");
  if (!(o.scale >= 0 && o.scale < 0.5)) c.fail("scale", "must be in [0, 0.5)");
  return o;
}

JitterDraw draw_jitter(const JitterOptions& opt, cv::Size crop, std::uint64_t seed) {
  Rng rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JitterDraw d;
  // Always four draws in this order, so that switching one part off does not
  // change the others.
  const double a = u(rng), b = u(rng), c = u(rng), m = u(rng);
  d.dx_px = a * opt.shift_x * crop.width;
  d.dy_px = b * opt.shift_y * crop.height;
  d.scale = std::exp(c * std::log1p(opt.scale));
  d.mirrored = opt.mirror && m < 0;
  return d;
}

cv::Mat apply_jitter(const cv::Mat& crop, const JitterDraw& d, int border) {
  // A new buffer for the mirror: flipping into a header of `crop` would flip the caller's crop in place.
  cv::Mat src;
  if (d.mirrored) cv::flip(crop, src, 1);
  else src = crop;
  // Pixel centres: x' = c + s (x - c) + dx with c the crop's centre.
  const double cx = 0.5 * (crop.cols - 1), cy = 0.5 * (crop.rows - 1);
  const cv::Matx23d m(d.scale, 0, cx - d.scale * cx + d.dx_px, 0, d.scale, cy - d.scale * cy + d.dy_px);
  cv::Mat out;
  cv::warpAffine(src, out, m, crop.size(), cv::INTER_LINEAR, border);
  return out;
}

LabelledCrops add_jittered_copies(const LabelledCrops& in, const JitterOptions& opt, int threads) {
  std::vector<std::size_t> first(in.images.size() + 1, 0);  // first copy index of crop i
  for (std::size_t i = 0; i < in.images.size(); ++i)
    first[i + 1] = first[i] + std::size_t(in.labels[i] > 0 ? opt.positive_copies : opt.negative_copies);
  std::vector<cv::Mat> copies(first.back());
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads))
  for (long i = 0; i < long(in.images.size()); ++i) {
    const std::size_t ui = std::size_t(i);
    for (std::size_t k = 0; first[ui] + k < first[ui + 1]; ++k)
      copies[first[ui] + k] =
          apply_jitter(in.images[ui], draw_jitter(opt, in.images[ui].size(), derive_seed(opt.seed, ui, k)), opt.border);
  }
  LabelledCrops out = in;
  for (std::size_t i = 0; i < in.images.size(); ++i)
    for (std::size_t k = 0; first[i] + k < first[i + 1]; ++k) {
      out.images.push_back(copies[first[i] + k]);
      out.labels.push_back(in.labels[i]);
      out.files.push_back(in.files[i] + "#jitter" + std::to_string(k));
    }
  return out;
}

}  // namespace tagalong
