#include "experiments/sim/appearance.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iostream>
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
        std::size_t k = std::size_t(derive_seed(seed, 41, i) % crops.size());
        for (std::size_t tries = 0; tries < 40 && !st.cutout; ++tries, k = (k + 1) % crops.size()) {
          if (used.count(crops[k])) continue;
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
  return out;
}

}  // namespace tagalong::sim
