#include "train/synthetic_daimler.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace tagalong {
namespace {

constexpr int kSuper = 4;  // render at 4x and downsample (anti-aliasing)

double uni(Rng& r, double a, double b) { return std::uniform_real_distribution<double>(a, b)(r); }

cv::Mat background(Rng& rng, cv::Size big) {
  cv::Mat img(big, CV_32F);
  const double mean = uni(rng, 50, 200);
  cv::randn(img, mean, uni(rng, 5, 30));
  cv::GaussianBlur(img, img, cv::Size(0, 0), uni(rng, 1.0, 6.0));
  const int kind = int(uni(rng, 0, 3));
  if (kind == 0) {  // stripes (walls, pavement)
    const double ang = uni(rng, 0, CV_PI), period = uni(rng, 8, 40), amp = uni(rng, 5, 35);
    for (int y = 0; y < big.height; ++y)
      for (int x = 0; x < big.width; ++x)
        img.at<float>(y, x) += float(amp * std::sin((x * std::cos(ang) + y * std::sin(ang)) * 2 * CV_PI / period));
  } else if (kind == 1) {  // blobs
    for (int k = 0; k < 4; ++k)
      cv::ellipse(img, cv::Point(int(uni(rng, 0, big.width)), int(uni(rng, 0, big.height))),
                  cv::Size(int(uni(rng, 4, 30)), int(uni(rng, 4, 30))), uni(rng, 0, 180), 0, 360,
                  cv::Scalar(mean + uni(rng, -50, 50)), -1, cv::LINE_AA);
  }
  return img;
}

void clutter(Rng& rng, cv::Mat& img) {
  const cv::Size s = img.size();
  const int n = 1 + int(uni(rng, 0, 3));
  for (int k = 0; k < n; ++k) {
    const cv::Scalar c(uni(rng, 0, 255));
    switch (int(uni(rng, 0, 4))) {
      case 0: {  // pole
        const int x = int(uni(rng, 0, s.width)), w = int(uni(rng, 3, 14));
        cv::rectangle(img, cv::Rect(x, 0, w, s.height), c, -1);
        break;
      }
      case 1:  // box
        cv::rectangle(img, cv::Rect(int(uni(rng, -10, s.width)), int(uni(rng, -10, s.height)), int(uni(rng, 10, 60)),
                                    int(uni(rng, 10, 80))),
                      c, -1);
        break;
      case 2:  // edge / line
        cv::line(img, cv::Point(int(uni(rng, 0, s.width)), int(uni(rng, 0, s.height))),
                 cv::Point(int(uni(rng, 0, s.width)), int(uni(rng, 0, s.height))), c, int(uni(rng, 2, 8)), cv::LINE_AA);
        break;
      default:  // blob
        cv::circle(img, cv::Point(int(uni(rng, 0, s.width)), int(uni(rng, 0, s.height))), int(uni(rng, 4, 20)), c, -1,
                   cv::LINE_AA);
    }
  }
}

cv::Mat finish(Rng& rng, const cv::Mat& big, cv::Size crop) {
  cv::Mat small, out;
  cv::resize(big, small, crop, 0, 0, cv::INTER_AREA);
  cv::Mat noise(crop, CV_32F);
  cv::randn(noise, 0, uni(rng, 1, 6));
  small += noise;
  small.convertTo(out, CV_8U);  // saturates to 0..255
  return out;
}

void seed_cv(Rng& rng) { cv::theRNG().state = rng(); }

}  // namespace

cv::Mat render_synthetic_pedestrian(std::uint64_t seed, cv::Size crop) {
  Rng rng(seed);
  seed_cv(rng);
  const cv::Size big(crop.width * kSuper, crop.height * kSuper);
  cv::Mat img = background(rng, big);
  if (uni(rng, 0, 1) < 0.3) clutter(rng, img);
  const double bg = cv::mean(img)[0];
  const double sign = uni(rng, 0, 1) < 0.7 ? -1 : 1;  // most people darker than the background
  const double contrast = uni(rng, 30, 90);
  auto shade = [&] { return cv::Scalar(std::clamp(bg + sign * (contrast + uni(rng, -15, 15)), 0.0, 255.0)); };
  // Figure geometry in big-image pixels; Daimler people fill most of the height.
  const double H = big.height * uni(rng, 0.78, 0.92), cx = big.width * (0.5 + uni(rng, -0.06, 0.06));
  const double top = (big.height - H) * uni(rng, 0.3, 0.7);
  const double head_r = H * 0.065, shoulder_w = H * uni(rng, 0.10, 0.14);
  const cv::Point head(int(cx), int(top + head_r));
  const double neck = top + 2 * head_r, hip = top + H * 0.52, foot = top + H;
  const cv::Scalar body = shade(), legs = shade();
  cv::circle(img, head, int(head_r), shade(), -1, cv::LINE_AA);
  std::vector<cv::Point> torso = {{int(cx - shoulder_w), int(neck)}, {int(cx + shoulder_w), int(neck)},
                                  {int(cx + shoulder_w * 0.8), int(hip)}, {int(cx - shoulder_w * 0.8), int(hip)}};
  cv::fillConvexPoly(img, torso, body, cv::LINE_AA);
  const double stride = H * uni(rng, 0.0, 0.16), leg_w = H * 0.055;
  cv::line(img, {int(cx - leg_w * 0.6), int(hip)}, {int(cx - stride), int(foot)}, legs, int(leg_w * 1.6), cv::LINE_AA);
  cv::line(img, {int(cx + leg_w * 0.6), int(hip)}, {int(cx + stride), int(foot)}, legs, int(leg_w * 1.6), cv::LINE_AA);
  const double swing = H * uni(rng, 0.0, 0.1);
  cv::line(img, {int(cx - shoulder_w), int(neck + 4)}, {int(cx - shoulder_w - swing), int(hip)}, body, int(leg_w * 1.1), cv::LINE_AA);
  cv::line(img, {int(cx + shoulder_w), int(neck + 4)}, {int(cx + shoulder_w + swing), int(hip)}, body, int(leg_w * 1.1), cv::LINE_AA);
  return finish(rng, img, crop);
}

cv::Mat render_synthetic_background(std::uint64_t seed, cv::Size crop) {
  Rng rng(seed);
  seed_cv(rng);
  const cv::Size big(crop.width * kSuper, crop.height * kSuper);
  cv::Mat img = background(rng, big);
  if (uni(rng, 0, 1) < 0.8) clutter(rng, img);
  return finish(rng, img, crop);
}

std::string write_synthetic_daimler(const std::string& dir, const SyntheticDaimlerOptions& opt) {
  namespace fs = std::filesystem;
  for (std::size_t s = 0; s < opt.sets.size(); ++s) {
    for (int cls = 0; cls < 2; ++cls) {
      const fs::path folder = fs::path(dir) / opt.sets[s] / (cls == 0 ? "ped_examples" : "non-ped_examples");
      fs::create_directories(folder);
      const int n = cls == 0 ? opt.positives_per_set : opt.negatives_per_set;
      for (int i = 0; i < n; ++i) {
        const std::uint64_t seed = derive_seed(opt.seed, std::hash<std::string>{}(opt.sets[s]) * 2 + std::uint64_t(cls), std::uint64_t(i));
        const cv::Mat img = cls == 0 ? render_synthetic_pedestrian(seed, opt.crop) : render_synthetic_background(seed, opt.crop);
        char name[32];
        std::snprintf(name, sizeof name, "img_%05d.pgm", i);
        if (!cv::imwrite((folder / name).string(), img)) throw RuntimeError("cannot write " + (folder / name).string());
      }
    }
  }
  return dir;
}

}  // namespace tagalong
