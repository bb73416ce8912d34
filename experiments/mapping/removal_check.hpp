#pragma once
// The moving-object figure on a log with truth (simulated or made): a static
// map built at the true poses, checked against the beams' owners - cells
// where a person was hit must not be occupied, cells where the static world
// was hit should be.
#include "core/log.hpp"
#include "mapping/log_odds_map.hpp"

namespace tagalong::eval {

struct RemovalCheck {
  bool available = false;          // the log has truth poses and beam owners
  std::size_t scans = 0;
  std::size_t person_cells = 0;    // hit by a person beam, never by a world beam
  std::size_t person_occupied = 0; // of those, occupied in the static map
  std::size_t target_occupied = 0;      // ... of those, the followed person's (id 0)
  std::size_t person_occupied_raw = 0;  // ... in the map without removal
  // ... of the occupied ones, those next to a wall cell (8-neighbour): a wall
  // drawn one cell off (the wall figure's own tolerance) lands there when the
  // person stood against it (return_obstacle-3, session 6).
  std::size_t person_occupied_by_wall = 0;
  std::size_t wall_cells = 0;      // hit by a world beam
  std::size_t wall_present = 0;    // of those, occupied in the static map
  std::size_t wall_near = 0;       // ... or with an occupied 8-neighbour (1 cell tolerance)
  double wall_fraction() const { return wall_cells ? double(wall_present) / double(wall_cells) : 0.0; }
  double wall_near_fraction() const { return wall_cells ? double(wall_near) / double(wall_cells) : 0.0; }
};

// Where the tracked people are at scan k (robot base frame): the followed
// person and the others, as the people tracker would report them; on a
// simulated log the truth stands in for the tracker. Empty when unknown
// (real logs: the map then relies on range-data subtraction alone).
std::vector<Eigen::Vector2d> tracked_people_at(const Log& log, std::size_t k);

// The map is built at the true poses, or at `map_poses` (an estimated
// trajectory, e.g. our ICP's) when given: those are first registered to the
// truth by the best rigid fit (as for ATE), so the estimate's drift counts.
// The cells a person or the static world was hit in always come from the
// true poses.
RemovalCheck check_moving_object_removal(const Log& log, const mapping::OccupancyOptions& opt,
                                         const std::vector<Pose2>* map_poses = nullptr);

}  // namespace tagalong::eval
