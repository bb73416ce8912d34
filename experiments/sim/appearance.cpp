#include "experiments/sim/appearance.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace tagalong::sim {
namespace fs = std::filesystem;

namespace {
bool same(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

void warn_missing(const Scenario& s, const PersonSpec& p, const std::string& pos_dir) {
  // Once per process: a suite of hundreds of logs should not repeat it.
  static std::atomic<bool> said{false};
  if (said.exchange(true)) return;
  std::cerr << "warning: " << s.file << ": " << p.field << ".appearance: inria asks for real pedestrian crops, but "
            << (pos_dir.empty() ? std::string("no data folder was found (../shared/data/inria/pos)") : pos_dir + " is absent or empty")
            << "; drawing procedural figures instead\n";
}
}  // namespace

cv::Mat cutout_patchwork(const Cutout& cut, int width_px, int height_px, int cell_px, std::uint64_t seed) {
  const cv::Mat& m = cut.bgra;
  if (m.empty() || m.type() != CV_8UC4 || width_px < 1 || height_px < 1 || cell_px < 1) return {};
  std::vector<cv::Rect> cells;
  for (int y = 0; y + cell_px <= m.rows; y += cell_px)
    for (int x = 0; x + cell_px <= m.cols; x += cell_px) {
      bool opaque = true;
      for (int v = y; v < y + cell_px && opaque; ++v)
        for (int u = x; u < x + cell_px && opaque; ++u) opaque = m.at<cv::Vec4b>(v, u)[3] >= 250;
      if (opaque) cells.emplace_back(x, y, cell_px, cell_px);
    }
  if (cells.empty()) return {};
  Rng rng(seed);
  std::vector<std::size_t> order;
  cv::Mat out(height_px, width_px, CV_8UC3);
  std::size_t next = 0;
  for (int y = 0; y < height_px; y += cell_px)
    for (int x = 0; x < width_px; x += cell_px) {
      // Each cell once per round, rounds reshuffled: equal use of every cell.
      if (next == order.size()) {
        order.resize(cells.size());
        std::iota(order.begin(), order.end(), std::size_t(0));
        std::shuffle(order.begin(), order.end(), rng);
        next = 0;
      }
      const cv::Rect src = cells[order[next++]];
      const cv::Rect dst = cv::Rect(x, y, cell_px, cell_px) & cv::Rect(0, 0, width_px, height_px);
      for (int v = 0; v < dst.height; ++v)
        for (int u = 0; u < dst.width; ++u) {
          const cv::Vec4b p = m.at<cv::Vec4b>(src.y + v, src.x + u);
          out.at<cv::Vec3b>(dst.y + v, dst.x + u) = {p[0], p[1], p[2]};
        }
    }
  return out;
}

Appearance choose_appearance(const Scenario& s, const std::string& pos_dir, std::uint64_t seed,
                             std::vector<Obstacle>& obstacles) {
  Appearance out;
  const std::vector<std::string> crops = inria_crops(pos_dir);
  std::set<std::string> used;
  for (std::size_t i = 0; i < s.people.size(); ++i) {
    const PersonSpec& p = s.people[i];
    FigureStyle st{p.clothes, p.height_m, nullptr};
    std::string label = "procedural";
    if (p.appearance == "like_target") {
      st.clothes = out.styles.front().clothes;
      st.cutout = out.styles.front().cutout;
      label = "like_target";
    } else if (p.appearance == "inria" && crops.empty()) {
      out.inria_missing = true;
      warn_missing(s, p, pos_dir);
      label = "procedural (inria crops absent)";
    } else if (p.appearance == "inria") {
      if (!p.inria_crop.empty()) {
        const std::string path = (fs::path(pos_dir) / p.inria_crop).string();
        if (!std::binary_search(crops.begin(), crops.end(), path))
          throw InputError(s.file, p.field + ".inria_crop", "no crop " + p.inria_crop + " in " + pos_dir);
        st.cutout = inria_cutout(path);
      } else {
        // A crop drawn from the seed, not used by anyone else in this log,
        // whose cut-out worked (a third of grabCut results are not a person).
        // Cyclists are skipped by name without counting as a try: their crops
        // sort together (a block of ~150 in INRIA's pos folder), which would
        // otherwise exhaust the tries and leave the person procedural.
        std::size_t k = std::size_t(derive_seed(seed, 41, i) % crops.size());
        for (std::size_t tries = 0, seen = 0; tries < 40 && seen < crops.size() && !st.cutout;
             ++seen, k = (k + 1) % crops.size()) {
          if (used.count(crops[k]) || is_cyclist_crop(crops[k])) continue;
          ++tries;
          auto c = inria_cutout(crops[k]);
          if (usable(*c)) st.cutout = c;
        }
      }
      if (st.cutout) {
        used.insert(fs::path(pos_dir).append(st.cutout->source).string());
        st.clothes.shirt = st.cutout->shirt;
        st.clothes.trousers = st.cutout->trousers;
        label = "inria:" + st.cutout->source;
      }
    }
    out.styles.push_back(st);
    out.labels.push_back(label);
  }
  // The target's real colours replace its scenario colours wherever those
  // were used to dress a distractor.
  const Clothes& was = s.people.front().clothes;
  const Clothes& now = out.styles.front().clothes;
  if (out.styles.front().cutout) {
    for (std::size_t i = 1; i < s.people.size(); ++i) {
      FigureStyle& st = out.styles[i];
      if (st.cutout) continue;
      if (same(st.clothes.shirt, was.shirt)) st.clothes.shirt = now.shirt;
      if (same(st.clothes.trousers, was.trousers)) st.clothes.trousers = now.trousers;
    }
    for (Obstacle& o : obstacles)
      if (same(o.colour, was.shirt)) o.colour = now.shirt;
  }
  // Obstacles in the target's own colours: its cut-out's patchwork at the
  // cut-out's scale (pixels per metre of the target's height), cells of
  // about 8 cm, so that colour alone cannot tell the object from the target.
  if (const auto& cut = out.styles.front().cutout)
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      Obstacle& o = obstacles[k];
      if (!o.target_texture) continue;
      const double px_per_m = cut->bgra.rows / std::max(0.5, out.styles.front().height_m);
      const double w_m = o.shape == Obstacle::Shape::Cylinder ? 2 * o.radius_m : std::max(o.size_x_m, o.size_y_m);
      cv::Mat tex = cutout_patchwork(*cut, std::max(1, int(std::lround(w_m * px_per_m))),
                                     std::max(1, int(std::lround(o.height_m * px_per_m))),
                                     std::max(1, int(std::lround(0.08 * px_per_m))), derive_seed(seed, 43, k));
      if (!tex.empty()) o.texture = std::make_shared<const cv::Mat>(std::move(tex));
    }
  return out;
}

}  // namespace tagalong::sim
