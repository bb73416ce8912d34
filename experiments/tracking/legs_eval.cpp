#include "experiments/tracking/legs_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "laser/representative_points.hpp"

namespace tagalong::legs {

std::vector<Scored> baseline_legs(const LaserScan& s, double jump) {
  std::vector<Scored> out;
  const std::size_t n = s.size();
  // Segments of consecutive valid beams without a range jump.
  std::vector<std::pair<std::size_t, std::size_t>> seg;
  std::size_t i = 0;
  while (i < n) {
    if (!s.is_valid(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && s.is_valid(j + 1) && std::abs(s.ranges_m[j + 1] - s.ranges_m[j]) <= jump) ++j;
    seg.push_back({i, j});
    i = j + 1;
  }
  auto edge_range = [&](long b) { return (b < 0 || b >= long(n) || !s.is_valid(std::size_t(b))) ? 1e9 : double(s.ranges_m[std::size_t(b)]); };
  for (const auto& [a, b] : seg) {
    const double width = (s.point(a) - s.point(b)).norm();
    if (width < 0.05 || width > 0.25) continue;
    double mean_r = 0;
    Eigen::Vector2d c(0, 0);
    for (std::size_t k = a; k <= b; ++k) {
      mean_r += s.ranges_m[k];
      c += s.point(k);
    }
    mean_r /= double(b - a + 1);
    c /= double(b - a + 1);
    const double left = edge_range(long(a) - 1) - mean_r, right = edge_range(long(b) + 1) - mean_r;
    const double step = std::min(std::min(left, right), 0.7);
    if (step <= 0) continue;  // not a local minimum
    out.push_back({c + c.normalized() * 0.06, step});
  }
  return out;
}

double auc(std::vector<double> pos, std::vector<double> neg) {
  if (pos.empty() || neg.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(neg.begin(), neg.end());
  double wins = 0;
  for (double x : pos) {
    const auto lo = std::lower_bound(neg.begin(), neg.end(), x), hi = std::upper_bound(neg.begin(), neg.end(), x);
    wins += double(lo - neg.begin()) + 0.5 * double(hi - lo);
  }
  return wins / (double(pos.size()) * double(neg.size()));
}

void add_point_scores(const LaserScan& s, const std::vector<Eigen::Vector2d>& labels, const laser::LegTemplateMatcher& m,
                      PointScores& out, double on_leg, double off_leg, double max_range) {
  for (const auto& p : laser::representative_points(s, m.options())) {
    if (p.range_m > max_range) continue;
    double d = std::numeric_limits<double>::infinity();
    for (const auto& l : labels) d = std::min(d, (l - p.xy_m).norm());
    if (d < on_leg) out.on_leg.push_back(m.score(s, p).L);
    else if (d > off_leg) out.off_leg.push_back(m.score(s, p).L);
  }
}

MethodResult evaluate(const std::string& name, const std::vector<std::vector<Scored>>& det,
                      const std::vector<std::vector<Eigen::Vector2d>>& lab, double radius) {
  MethodResult r;
  r.name = name;
  r.scans = lab.size();
  struct Hit {
    double score;
    bool tp;
  };
  std::vector<Hit> hits;
  const double r2 = radius * radius;
  for (std::size_t k = 0; k < lab.size() && k < det.size(); ++k) {
    r.labels += lab[k].size();
    std::vector<Scored> d = det[k];
    std::sort(d.begin(), d.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
    std::vector<bool> used(lab[k].size(), false);
    for (const auto& x : d) {
      int best = -1;
      double bd = r2;
      for (std::size_t l = 0; l < lab[k].size(); ++l)
        if (!used[l] && (lab[k][l] - x.xy_m).squaredNorm() <= bd) {
          bd = (lab[k][l] - x.xy_m).squaredNorm();
          best = int(l);
        }
      if (best >= 0) used[std::size_t(best)] = true;
      hits.push_back({x.score, best >= 0});
    }
  }
  r.detections = hits.size();
  if (hits.empty() || r.labels == 0) return r;
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.score > b.score; });
  std::vector<double> prec, rec;
  double tp = 0, best_f1 = -1;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    tp += hits[i].tp ? 1 : 0;
    const double p = tp / double(i + 1), q = tp / double(r.labels);
    // Operating point only where the score changes (ties share a threshold).
    if (i + 1 == hits.size() || hits[i + 1].score != hits[i].score) {
      const double f1 = p + q > 0 ? 2 * p * q / (p + q) : 0;
      if (f1 > best_f1) {
        best_f1 = f1;
        r.precision = p;
        r.recall = q;
        r.threshold = hits[i].score;
      }
    }
    prec.push_back(p);
    rec.push_back(q);
  }
  for (std::size_t i = prec.size(); i-- > 1;) prec[i - 1] = std::max(prec[i - 1], prec[i]);
  double ap = 0, last_r = 0;
  for (std::size_t i = 0; i < prec.size(); ++i) {
    ap += (rec[i] - last_r) * prec[i];
    last_r = rec[i];
  }
  r.ap = ap;
  return r;
}

}  // namespace tagalong::legs
