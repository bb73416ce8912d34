#include "mapping/log_odds_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace tagalong::mapping {

LogOddsMap::LogOddsMap(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m, const OccupancyOptions& opt)
    : opt_(opt), origin_m_(min_m) {
  if (!(opt.resolution_m > 0) || !min_m.allFinite() || !max_m.allFinite())
    throw InputError("", "mapping.resolution_m", "grid resolution and bounds must be finite and positive");
  const Eigen::Vector2d ext = (max_m - min_m) / opt.resolution_m;
  const double cells = std::max(1.0, std::ceil(ext.x())) * std::max(1.0, std::ceil(ext.y()));
  if (cells > 4e8) throw RuntimeError("occupancy grid too large (" + std::to_string(cells) + " cells)");
  width_ = std::max(1, int(std::ceil(ext.x())));
  height_ = std::max(1, int(std::ceil(ext.y())));
  cells_.assign(std::size_t(width_) * height_, CellState{});
}

LogOddsMap LogOddsMap::for_trajectory(const std::vector<Pose2>& poses, const OccupancyOptions& opt) {
  Eigen::Vector2d lo(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : poses) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) continue;
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
  const double grow = opt.max_map_range_m + opt.margin_m;
  // Snap the origin to whole cells so that maps of the same place line up.
  Eigen::Vector2d mn = lo.array() - grow, mx = hi.array() + grow;
  mn = (mn / opt.resolution_m).array().floor() * opt.resolution_m;
  return LogOddsMap(mn, mx, opt);
}

Eigen::Vector2i LogOddsMap::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin_m_) / opt_.resolution_m;
  return {floor_to_cell(q.x()), floor_to_cell(q.y())};
}

// Walks the cells the segment from->to crosses (Amanatides & Woo) and clears
// each but the end cell; cells left before `through_until` (a fraction of the
// segment) count as seen through.
void LogOddsMap::trace(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double through_until) {
  const double res = opt_.resolution_m;
  Eigen::Vector2i c = cell_of(from);
  const Eigen::Vector2i end = cell_of(to);
  const Eigen::Vector2d d = to - from;
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dtx = d.x() != 0 ? res / std::abs(d.x()) : inf;
  const double dty = d.y() != 0 ? res / std::abs(d.y()) : inf;
  const Eigen::Vector2d cell_lo = origin_m_ + res * c.cast<double>();
  double tx = d.x() != 0 ? ((sx > 0 ? cell_lo.x() + res - from.x() : from.x() - cell_lo.x()) / std::abs(d.x())) : inf;
  double ty = d.y() != 0 ? ((sy > 0 ? cell_lo.y() + res - from.y() : from.y() - cell_lo.y()) / std::abs(d.y())) : inf;
  const int max_steps = std::abs(end.x() - c.x()) + std::abs(end.y() - c.y()) + 2;
  for (int step = 0; step < max_steps; ++step) {
    if (c == end) break;
    const double t_exit = std::min(tx, ty);
    if (in_bounds(c.x(), c.y())) {
      CellState& cs = cells_[idx(c.x(), c.y())];
      if (cs.hit_scan != scan_id_ && cs.free_scan != scan_id_) {
        cs.free_scan = scan_id_;
        cs.l = std::max(float(opt_.log_odds_min), cs.l + float(opt_.log_odds_free));
      }
      if (cs.appeared > 0 && t_exit < through_until && cs.appear_scan != scan_id_) cs.appeared = 0;  // it left
      if (cs.hits > 0 && t_exit < through_until && cs.through_scan != scan_id_ && cs.hit_scan != scan_id_) {
        cs.through_scan = scan_id_;
        if (cs.through < 65535) ++cs.through;
      }
    }
    if (tx < ty) {
      tx += dtx;
      c.x() += sx;
    } else {
      ty += dty;
      c.y() += sy;
    }
  }
}

std::size_t LogOddsMap::integrate(const LaserScan& scan, const Pose2& robot_pose) {
  return integrate(scan, robot_pose, {});
}

std::size_t LogOddsMap::integrate(const LaserScan& scan, const Pose2& robot_pose,
                                  const std::vector<Eigen::Vector2d>& people_base) {
  std::vector<Eigen::Vector2d> people;  // world frame
  for (const auto& p : people_base)
    if (p.allFinite()) people.push_back(robot_pose * p);
  const double r2_person = opt_.followed_person_radius_m * opt_.followed_person_radius_m;
  const Pose2 sensor = robot_pose * scan.mount;
  if (!std::isfinite(sensor.x_m) || !std::isfinite(sensor.y_m) || !std::isfinite(sensor.theta_rad)) return 0;
  const Eigen::Vector2d o = sensor.translation();
  const double reach = opt_.max_map_range_m;
  const bool have_valid = scan.valid.size() == scan.size();
  std::size_t used = 0;
  // Hits first, so that a cell hit by one beam of this scan is not also
  // cleared by a neighbouring beam of the same scan.
  std::vector<std::pair<Eigen::Vector2d, double>> clear_only, with_hit;
  std::vector<double> keep_m;  // per hit: the last stretch before it that its beam does not clear
  // Hit points (world) of the beams that will mark, for the surface's direction at each hit.
  std::vector<Eigen::Vector2d> ends(scan.size(), Eigen::Vector2d(NAN, NAN));
  for (std::size_t i = 0; opt_.grazing_keep_cells > 0 && i < scan.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0f || (scan.range_max_m > 0 && r >= scan.range_max_m) || r > reach) continue;
    if ((have_valid && !scan.is_valid(i)) || r < scan.range_min_m) continue;
    const double a = sensor.theta_rad + scan.angle_rad(i);
    ends[i] = o + double(r) * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  // A beam ending on a surface at incidence alpha runs within
  // grazing_keep_cells cells of it for the last k res / sin(alpha) metres:
  // those cells hold the surface, the beam proves nothing free there. Along
  // a corridor's far walls the beams graze, and a pose off by 0.1 deg let
  // them clear the wall the other passes had marked (simulated walls within
  // a cell 95.8-96.6 % on lookalike-4 and paper-corridor at ATE 3-12 mm).
  auto grazing_keep = [&](std::size_t i, const Eigen::Vector2d& dir, double r) {
    if (!(opt_.grazing_keep_cells > 0)) return 0.0;
    const Eigen::Vector2d& p = ends[i];
    // Farther neighbours are taken for another surface. At grazing incidence
    // neighbouring hits lie far apart (0.5 deg at 10 m and 10 deg: 0.5 m):
    // 0.3 m left lookalike-4 and paper-corridor at 97.4-98.0 %, 0.6 and 1.0
    // m brought both above 98 % (session 6).
    constexpr double kNeighbourM = 0.6;
    const bool a = i > 0 && ends[i - 1].allFinite() && (ends[i - 1] - p).norm() < kNeighbourM;
    const bool b = i + 1 < ends.size() && ends[i + 1].allFinite() && (ends[i + 1] - p).norm() < kNeighbourM;
    if (!a && !b) return 0.0;
    const Eigen::Vector2d t = (b ? ends[i + 1] : p) - (a ? ends[i - 1] : p);
    if (!(t.norm() > 1e-9)) return 0.0;
    const double sin_inc = std::abs(dir.x() * t.y() - dir.y() * t.x()) / t.norm();
    constexpr double kMaxKeepM = 1.0, kMinSin = 0.05;  // at most 1 m, from 3 deg of incidence down
    return std::min({kMaxKeepM, 0.9 * r, opt_.grazing_keep_cells * opt_.resolution_m / std::max(sin_inc, kMinSin)});
  };
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0f) continue;  // no information
    const bool max_range = scan.range_max_m > 0 && r >= scan.range_max_m;
    if (!max_range && ((have_valid && !scan.is_valid(i)) || r < scan.range_min_m)) continue;
    const double a = sensor.theta_rad + scan.angle_rad(i);
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    if (max_range || r > reach) {
      // A beam without a return clears (up to a shorter reach: such beams
      // also come from glass, black surfaces and misses) but is no proof
      // that a cell was seen through, so it never removes a moving object.
      const double len = std::min<double>(max_range ? scan.range_max_m : r, max_range ? opt_.max_range_clear_m : reach);
      clear_only.push_back({o + len * dir, 0.0});
    } else {
      const Eigen::Vector2d end = o + double(r) * dir;
      bool on_person = false;
      for (const auto& p : people) on_person = on_person || (end - p).squaredNorm() <= r2_person;
      if (on_person) {
        // Free space up to the person, nothing about the cells at and behind.
        const double len = std::max(0.0, double(r) - opt_.followed_person_radius_m);
        if (len > 0) clear_only.push_back({o + len * dir, 0.0});
      } else if (opt_.appear_free_log_odds < 0 && in_open_space(cell_of(end)) && !persists(cell_of(end))) {
        // Something stands in open space: free up to it, no mark.
        ++appeared_beams_;
        const double len = std::max(0.0, double(r) - opt_.resolution_m);
        if (len > 0) clear_only.push_back({o + len * dir, 0.0});
      } else {
        with_hit.push_back({end, 1.0 - opt_.see_through_margin_m / std::max<double>(r, 1e-3)});
        keep_m.push_back(grazing_keep(i, dir, double(r)));
      }
    }
    ++used;
  }
  for (const auto& h : with_hit) {
    const Eigen::Vector2i c = cell_of(h.first);
    if (!in_bounds(c.x(), c.y())) continue;
    CellState& cs = cells_[idx(c.x(), c.y())];
    if (cs.hit_scan == scan_id_) continue;
    cs.hit_scan = scan_id_;
    cs.l = std::min(float(opt_.log_odds_max), cs.l + float(opt_.log_odds_hit));
    if (cs.hits < 65535) ++cs.hits;
    cs.through = 0;
  }
  for (std::size_t j = 0; j < with_hit.size(); ++j) {
    // Cleared up to the kept stretch; the see-through bound stays where it was.
    const auto& [end, through] = with_hit[j];
    const double r = (end - o).norm(), len = r - keep_m[j];
    trace(o, o + (end - o) * (len / r), through * r / len);
  }
  for (const auto& h : clear_only) {
    trace(o, h.first, h.second);
    const Eigen::Vector2i c = cell_of(h.first);
    if (in_bounds(c.x(), c.y())) {
      CellState& cs = cells_[idx(c.x(), c.y())];
      if (cs.hit_scan != scan_id_ && cs.free_scan != scan_id_) {
        cs.free_scan = scan_id_;
        cs.l = std::max(float(opt_.log_odds_min), cs.l + float(opt_.log_odds_free));
      }
    }
  }
  ++scan_id_;
  return used;
}

// Counts the scans that hit the open-space cell c (once per scan); true once
// it has stayed long enough to be a new obstacle.
bool LogOddsMap::persists(const Eigen::Vector2i& c) {
  CellState& cs = cells_[idx(c.x(), c.y())];
  if (cs.appear_scan != scan_id_ && cs.appeared < 65535) {
    cs.appear_scan = scan_id_;
    ++cs.appeared;
  }
  return cs.appeared >= opt_.appear_persist_scans;
}

bool LogOddsMap::in_open_space(const Eigen::Vector2i& c) const {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!in_bounds(c.x() + dx, c.y() + dy)) return false;
      if (cells_[idx(c.x() + dx, c.y() + dy)].l > opt_.appear_free_log_odds) return false;
    }
  return true;
}

bool LogOddsMap::moving(int ix, int iy) const {
  const CellState& cs = cells_[idx(ix, iy)];
  return cs.hits > 0 && cs.through >= opt_.min_see_through;
}

std::size_t LogOddsMap::moving_cells() const {
  std::size_t n = 0;
  for (int iy = 0; iy < height_; ++iy)
    for (int ix = 0; ix < width_; ++ix) n += moving(ix, iy) ? 1 : 0;
  return n;
}

OccupancyGrid LogOddsMap::empty_grid() const {
  OccupancyGrid g(width_, height_, opt_.resolution_m, Cell::Unknown);
  g.origin_m = origin_m_;
  return g;
}

OccupancyGrid LogOddsMap::raw_map() const {
  OccupancyGrid g = empty_grid();
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const float l = cells_[k].l;
    if (l > opt_.occupied_above) g.cells[k] = Cell::Occupied;
    else if (l < opt_.free_below) g.cells[k] = Cell::Free;
  }
  return g;
}

OccupancyGrid LogOddsMap::static_map() const {
  OccupancyGrid g = raw_map();
  for (int iy = 0; iy < height_; ++iy)
    for (int ix = 0; ix < width_; ++ix)
      if (moving(ix, iy)) g.at(ix, iy) = Cell::Free;
  return g;
}

}  // namespace tagalong::mapping
