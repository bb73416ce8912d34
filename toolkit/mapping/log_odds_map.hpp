#pragma once
// Log-odds occupancy grid built from scans at known poses, with moving-object
// removal by subtraction of range data taken at different times (the paper's
// ref. [14]): a cell seen occupied at one time and seen through later (a beam
// passed it and ended well beyond) was a moving object - a person - and is
// dropped from the static map.
#include <cstdint>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"

namespace tagalong::mapping {

struct OccupancyOptions {
  double resolution_m = 0.05;      // the default; the paper gives none
  double log_odds_hit = 0.85;      // ~ p = 0.7 per hit
  double log_odds_free = -0.4;     // ~ p = 0.4 per pass
  double log_odds_min = -2.0, log_odds_max = 3.5;  // clamps keep the map able to change
  double occupied_above = 0.5;     // static map: log-odds above -> occupied
  double free_below = -0.3;        // ... below -> free, between -> unknown
  double max_map_range_m = 20.0;   // longer beams clear to here and mark nothing
  double max_range_clear_m = 10.0; // beams with no return (at range_max) clear this far
  // Moving objects: a pass counts as "seen through" only when the beam ends
  // at least this far beyond the cell (so grazing beams at walls do not).
  double see_through_margin_m = 0.25;
  // Scans that saw through a cell since it was last hit: at least this many
  // and the cell held a moving object. A wall is hit again before pose noise
  // lets this many grazing beams through it.
  int min_see_through = 3;
  // A beam does not clear the last stretch before its hit where it runs
  // within this many cells of the surface it hit (log_odds_map.cpp); 0: it
  // clears up to the hit. Three quarters of a cell: a wall in the upper
  // part of its cells is not cleared by the beams grazing it (half a cell
  // kept, they crossed those cells' near half and a pose 5 mm off lost 3 %
  // of a wall; a whole cell kept did better on the maps and worse on the
  // robot's way home, configs/paper.yaml).
  double grazing_keep_cells = 0.75;
  // Beams ending within this distance of a tracked person (the followed one
  // or another; the people tracker knows where) clear up to the person and
  // mark nothing: a person who stands still until the log ends is never seen
  // through, yet is no wall.
  double followed_person_radius_m = 0.4;
  // Moving objects seen arriving: a beam ending in a cell that the map holds
  // as free with all 8 neighbours (log-odds at or below this; ~4 passes
  // without a hit) hit something that stands where there was nothing - a
  // person walking into open space - and marks nothing; a wall's cell has
  // occupied neighbours along the wall. Catches people seen only once or
  // standing still, whom no later beam sees through. 0 or above: off.
  double appear_free_log_odds = -1.2;
  // ...unless it stays: hit in this many scans (without being seen through
  // in between) it is a new obstacle (the return way's, a parked cart) and
  // is marked. A walking person covers a cell for a few scans at 10 Hz.
  int appear_persist_scans = 10;
  double margin_m = 2.0;           // grid bounds: trajectory box grown by max range + this
};

class LogOddsMap {
 public:
  // A grid covering [min_m, max_m].
  LogOddsMap(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m, const OccupancyOptions& opt = {});
  // Bounds covering every pose plus the beam reach.
  static LogOddsMap for_trajectory(const std::vector<Pose2>& poses, const OccupancyOptions& opt = {});

  // Adds one scan taken with the robot base at `robot_pose` (the scan's mount
  // places the sensor). Invalid beams are ignored; max-range beams clear
  // without marking. Returns the number of beams used.
  std::size_t integrate(const LaserScan& scan, const Pose2& robot_pose);
  // The same, with beams ending near any of `people_base` (positions in the
  // robot base frame, e.g. the tracked target) treated as described at
  // `followed_person_radius_m`.
  std::size_t integrate(const LaserScan& scan, const Pose2& robot_pose, const std::vector<Eigen::Vector2d>& people_base);

  // Moving objects removed.
  OccupancyGrid static_map() const;
  // Plain log-odds thresholds, moving objects kept (for comparison).
  OccupancyGrid raw_map() const;

  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const;
  float log_odds(int ix, int iy) const { return cells_[idx(ix, iy)].l; }
  int hits(int ix, int iy) const { return cells_[idx(ix, iy)].hits; }
  int see_through(int ix, int iy) const { return cells_[idx(ix, iy)].through; }  // since the last hit
  bool moving(int ix, int iy) const;
  std::size_t moving_cells() const;
  std::size_t appeared_beams() const { return appeared_beams_; }  // beams that hit open space (not marked)
  int width() const { return width_; }
  int height() const { return height_; }
  const OccupancyOptions& options() const { return opt_; }

 private:
  struct CellState {
    float l = 0;
    std::uint16_t hits = 0, through = 0, appeared = 0;
    std::int32_t hit_scan = -1, free_scan = -1, through_scan = -1, appear_scan = -1;
  };
  std::size_t idx(int ix, int iy) const { return std::size_t(iy) * width_ + ix; }
  void trace(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double through_until);
  OccupancyGrid empty_grid() const;

  OccupancyOptions opt_;
  Eigen::Vector2d origin_m_;
  int width_ = 0, height_ = 0;
  std::vector<CellState> cells_;
  std::int32_t scan_id_ = 0;
  std::size_t appeared_beams_ = 0;
  bool in_open_space(const Eigen::Vector2i& c) const;
  bool persists(const Eigen::Vector2i& c);
};

}  // namespace tagalong::mapping
