#include "experiments/sim/trajectory_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace tagalong::sim {

std::map<int, ObsmatTrack> read_obsmat(const std::string& path, double step_s) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open trajectory file");
  struct Row {
    double frame, x, y;
  };
  std::map<int, std::vector<Row>> rows;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    double v[8];
    for (double& x : v)
      if (!(ss >> x)) throw InputError(path, "line " + std::to_string(lineno), "expected 8 numbers: frame id x z y vx vz vy");
    for (double x : v)
      if (!std::isfinite(x)) throw InputError(path, "line " + std::to_string(lineno), "non-finite number");
    if (v[1] != std::floor(v[1])) throw InputError(path, "line " + std::to_string(lineno), "id is not an integer");
    rows[int(v[1])].push_back({v[0], v[2], v[4]});
  }
  if (rows.empty()) throw InputError(path, "", "no trajectory rows");
  double frame_step = 1e18;
  for (auto& [id, r] : rows) {
    std::sort(r.begin(), r.end(), [](const Row& a, const Row& b) { return a.frame < b.frame; });
    for (std::size_t i = 1; i < r.size(); ++i)
      if (r[i].frame > r[i - 1].frame) frame_step = std::min(frame_step, r[i].frame - r[i - 1].frame);
  }
  if (frame_step == 1e18) frame_step = 1;
  std::map<int, ObsmatTrack> out;
  for (auto& [id, r] : rows)
    for (const Row& row : r) {
      auto& k = out[id].keys;
      const double t = row.frame / frame_step * step_s;
      if (!k.empty() && t <= k.back().t_s) continue;  // duplicate frame
      k.push_back({t, row.x, row.y});
    }
  return out;
}

std::vector<Key> map_track(const ObsmatTrack& track, double ox, double oy, double rot, double t0, double t1,
                           double start_s) {
  std::vector<Key> out;
  if (track.keys.empty()) return out;
  const double c = std::cos(rot), s = std::sin(rot);
  const double first = track.keys.front().t_s;
  for (const Key& k : track.keys) {
    const double t = k.t_s - first;
    if (t < t0 || t > t1) continue;
    out.push_back({t - t0 + start_s, ox + c * k.x_m - s * k.y_m, oy + s * k.x_m + c * k.y_m});
  }
  return out;
}

}  // namespace tagalong::sim
