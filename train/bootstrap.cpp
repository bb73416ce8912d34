#include "train/bootstrap.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"

namespace tagalong {
namespace fs = std::filesystem;

MinedNegatives mine_hard_negatives(const BoostedModel& model, const BootstrapOptions& opt, int threads) {
  if (!fs::is_directory(opt.frames_dir)) throw InputError(opt.frames_dir, "--bootstrap-frames", "missing folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(opt.frames_dir))
    if (e.is_regular_file()) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm" || ext == ".bmp")
        files.push_back(e.path());
    }
  std::sort(files.begin(), files.end());
  struct Hit {
    float score;
    cv::Rect box;  // frame pixels
  };
  std::vector<std::vector<Hit>> hits(files.size());
  std::vector<std::size_t> scanned(files.size(), 0);
  std::vector<char> readable(files.size(), 0);
  const std::size_t per_frame = std::max<std::size_t>(1, opt.max_negatives / std::max<std::size_t>(1, files.size()));
  std::vector<cv::Mat> frames(files.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads))
  for (long k = 0; k < long(files.size()); ++k) {
    const cv::Mat img = cv::imread(files[std::size_t(k)].string(), cv::IMREAD_GRAYSCALE);
    if (img.empty() || img.cols < model.hog.window.width || img.rows < model.hog.window.height) continue;
    readable[std::size_t(k)] = 1;
    frames[std::size_t(k)] = img;
    const HogImage pyr(img, model.hog, {0, 0, opt.scale_step});
    std::vector<Hit>& h = hits[std::size_t(k)];
    for (const HogLevel& L : pyr.levels()) {
      const std::vector<float> s = model.score_all_windows(L);
      const cv::Size n = L.window_positions();
      scanned[std::size_t(k)] += s.size();
      for (int gy = 0; gy < n.height; ++gy)
        for (int gx = 0; gx < n.width; ++gx) {
          const float v = s[std::size_t(gy) * n.width + gx];
          if (v <= opt.threshold) continue;
          const double inv = 1.0 / L.scale();
          h.push_back({v, cv::Rect(int(std::lround(gx * L.grid_step().width * inv)), int(std::lround(gy * L.grid_step().height * inv)),
                                   int(std::lround(model.hog.window.width * inv)), int(std::lround(model.hog.window.height * inv)))});
        }
    }
    // The hardest per frame; ties broken by position so the choice is fixed.
    std::sort(h.begin(), h.end(), [](const Hit& a, const Hit& b) {
      if (a.score != b.score) return a.score > b.score;
      if (a.box.y != b.box.y) return a.box.y < b.box.y;
      if (a.box.x != b.box.x) return a.box.x < b.box.x;
      return a.box.height < b.box.height;
    });
  }
  MinedNegatives out;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (!readable[k]) continue;
    ++out.frames;
    out.windows_scanned += scanned[k];
    out.false_positives += hits[k].size();
    for (std::size_t i = 0; i < std::min(per_frame, hits[k].size()); ++i) {
      const cv::Rect& b = hits[k][i].box;
      out.crops.push_back(region_to_window(frames[k], b, model.hog.window));
      out.names.push_back(files[k].filename().string() + "@" + std::to_string(b.x) + "," + std::to_string(b.y) + "," +
                          std::to_string(b.width) + "," + std::to_string(b.height));
    }
  }
  if (out.frames == 0) throw InputError(opt.frames_dir, "--bootstrap-frames", "no readable frame larger than the window");
  return out;
}

}  // namespace tagalong
