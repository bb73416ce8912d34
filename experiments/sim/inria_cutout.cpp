#include "experiments/sim/inria_cutout.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong::sim {
namespace fs = std::filesystem;

namespace {
// The INRIA training crops: 96x160 with the 64x128 person window at (16,16);
// the person itself is about 96 px tall inside the window.
const cv::Rect kWindow(16, 16, 64, 128);

Rgb median_colour(const cv::Mat& bgra, int row0, int row1) {
  std::vector<int> ch[3];
  for (int v = std::max(0, row0); v < std::min(bgra.rows, row1); ++v)
    for (int u = 0; u < bgra.cols; ++u) {
      const cv::Vec4b p = bgra.at<cv::Vec4b>(v, u);
      if (p[3] < 200) continue;
      for (int c = 0; c < 3; ++c) ch[c].push_back(p[c]);
    }
  if (ch[0].empty()) return {};
  std::uint8_t m[3];
  for (int c = 0; c < 3; ++c) {
    std::nth_element(ch[c].begin(), ch[c].begin() + long(ch[c].size() / 2), ch[c].end());
    m[c] = std::uint8_t(ch[c][ch[c].size() / 2]);
  }
  return {m[2], m[1], m[0]};
}
// Colours and coverage from the picture alone, so a cut-out read back from
// the cache file is described exactly as a fresh one.
void describe(Cutout& c) {
  const int h = c.bgra.rows;
  c.shirt = median_colour(c.bgra, int(0.22 * h), int(0.45 * h));
  c.trousers = median_colour(c.bgra, int(0.60 * h), int(0.88 * h));
  int n = 0;
  for (int v = 0; v < c.bgra.rows; ++v)
    for (int u = 0; u < c.bgra.cols; ++u) n += c.bgra.at<cv::Vec4b>(v, u)[3] >= 128;
  c.coverage = double(n) / kWindow.area();
}

// The cache file of a crop: $TAGALONG_CACHE or ~/.cache/tagalong, keyed by the
// crop's name and byte size and the version of the cutting recipe; "" = no cache.
fs::path cache_file(const std::string& crop_path) {
  fs::path dir;
  if (const char* c = std::getenv("TAGALONG_CACHE")) dir = c;
  else if (const char* home = std::getenv("HOME")) dir = fs::path(home) / ".cache" / "tagalong";
  else return {};
  std::error_code ec;
  const auto size = fs::file_size(crop_path, ec);
  if (ec) return {};
  return dir / "inria-cutouts-v1" / (fs::path(crop_path).stem().string() + "-" + std::to_string(size) + ".png");
}

Cutout cut_out_cached(const std::string& path) {
  const fs::path cf = cache_file(path);
  std::error_code ec;
  if (!cf.empty() && fs::is_regular_file(cf, ec)) {
    Cutout c;
    c.bgra = cv::imread(cf.string(), cv::IMREAD_UNCHANGED);
    if (c.bgra.type() == CV_8UC4) {
      c.source = fs::path(path).filename().string();
      describe(c);
      return c;
    }
  }
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw RuntimeError("cannot read the INRIA crop " + path);
  Cutout c = cut_out_person(img, fs::path(path).filename().string());
  if (!cf.empty() && !c.bgra.empty()) {
    // PNG is lossless, so the cached picture equals the fresh one. Written
    // under a unique name, then renamed: concurrent writers do not tear it.
    fs::create_directories(cf.parent_path(), ec);
    const fs::path tmp = cf.string() + "." + std::to_string(reinterpret_cast<std::uintptr_t>(&c)) + ".tmp.png";
    if (!ec && cv::imwrite(tmp.string(), c.bgra)) fs::rename(tmp, cf, ec);
    if (ec) fs::remove(tmp, ec);
  }
  return c;
}
}  // namespace

std::vector<std::string> inria_crops(const std::string& pos_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (pos_dir.empty() || !fs::is_directory(pos_dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(pos_dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".png" || ext == ".PNG")) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Cutout cut_out_person(const cv::Mat& crop, const std::string& source) {
  Cutout out;
  out.source = source;
  if (crop.empty() || crop.type() != CV_8UC3) return out;
  // Scale crops of another size to the INRIA layout so the window is known.
  cv::Mat img = crop;
  if (img.cols != 96 || img.rows != 160) cv::resize(crop, img, cv::Size(96, 160), 0, 0, cv::INTER_AREA);
  // Seeds: outside the window is background; the window is probably
  // background; a body-shaped core (the central third of the width over the
  // middle 80 % of the height) is probably person, its spine surely person.
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(cv::GC_BGD));
  mask(kWindow).setTo(cv::GC_PR_BGD);
  mask(cv::Rect(32, 26, 32, 122)).setTo(cv::GC_PR_FGD);
  mask(cv::Rect(45, 44, 6, 44)).setTo(cv::GC_FGD);
  cv::Mat bgd, fgd;
  // grabCut's GMM initialisation draws from OpenCV's thread RNG: reseed it so
  // the cut-out does not depend on what ran before on this thread.
  const std::uint64_t saved = cv::theRNG().state;
  cv::theRNG().state = 0x1234abcdULL;
  cv::grabCut(img, mask, cv::Rect(), bgd, fgd, 3, cv::GC_INIT_WITH_MASK);
  cv::theRNG().state = saved;
  cv::Mat fg = (mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  cv::morphologyEx(fg, fg, cv::MORPH_OPEN, k);
  cv::morphologyEx(fg, fg, cv::MORPH_CLOSE, k);
  // Keep the component through the spine (the person), drop stray blobs.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > best_area) best = i, best_area = area;
  }
  if (best < 0) return out;
  fg = labels == best;
  const cv::Rect box = cv::boundingRect(fg) & cv::Rect(0, 0, img.cols, img.rows);
  // Soft edge: the binary mask blurred over ~1.5 px is the alpha.
  cv::Mat alpha;
  cv::GaussianBlur(fg, alpha, cv::Size(0, 0), 0.8);
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  ch.push_back(alpha);
  cv::Mat bgra;
  cv::merge(ch, bgra);
  out.bgra = bgra(box).clone();
  describe(out);
  return out;
}

double mask_symmetry(const cv::Mat& m) {
  if (m.empty() || m.type() != CV_8UC4) return 0;
  const int H = m.rows, W = m.cols;
  std::vector<double> centres;
  for (int v = 0; v < int(0.15 * H); ++v) {
    double s = 0;
    int n = 0;
    for (int u = 0; u < W; ++u)
      if (m.at<cv::Vec4b>(v, u)[3] >= 128) s += u + 0.5, ++n;  // pixel centres
    if (n > 0) centres.push_back(s / n);
  }
  if (centres.empty()) return 0;
  std::nth_element(centres.begin(), centres.begin() + long(centres.size() / 2), centres.end());
  const double spine = centres[centres.size() / 2];
  double left = 0, right = 0;
  for (int v = int(0.15 * H); v < int(0.6 * H); ++v)
    for (int u = 0; u < W; ++u)
      if (m.at<cv::Vec4b>(v, u)[3] >= 128) (u + 0.5 < spine ? left : right) += 1;
  const double hi = std::max(left, right);
  return hi > 0 ? std::min(left, right) / hi : 0;
}

bool is_cyclist_crop(const std::string& name) {
  return fs::path(name).filename().string().rfind("person_and_bike", 0) == 0;
}

bool usable(const Cutout& c) {
  // A person standing or walking is tall and narrow: most of the ~96 px
  // person's height, at most half as wide as tall (wider cuts hold a
  // neighbour, a bag or the background), and no more than half the window.
  if (c.bgra.empty() || c.bgra.rows < 78 || c.bgra.cols < 16 || 2 * c.bgra.cols > c.bgra.rows ||
      !(c.coverage > 0.12 && c.coverage < 0.5))
    return false;
  if (is_cyclist_crop(c.source)) return false;  // INRIA's own label for cyclists
  return mask_symmetry(c.bgra) >= 0.2;
}

std::shared_ptr<const Cutout> inria_cutout(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const Cutout>> cache;
  {
    std::lock_guard<std::mutex> lock(mu);
    const auto it = cache.find(path);
    if (it != cache.end()) return it->second;
  }
  auto c = std::make_shared<const Cutout>(cut_out_cached(path));
  std::lock_guard<std::mutex> lock(mu);
  // Two threads may have cut the same crop; both results are equal, keep the first.
  return cache.emplace(path, std::move(c)).first->second;
}

}  // namespace tagalong::sim
