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
  std::size_t person_cells = 0;    // hit by a person beam, never by a world beam
  std::size_t person_occupied = 0; // of those, occupied in the static map
  std::size_t person_occupied_raw = 0;  // ... in the map without removal
  std::size_t wall_cells = 0;      // hit by a world beam
  std::size_t wall_present = 0;    // of those, occupied in the static map
  std::size_t wall_near = 0;       // ... or with an occupied 8-neighbour (1 cell tolerance)
  double wall_fraction() const { return wall_cells ? double(wall_present) / double(wall_cells) : 0.0; }
  double wall_near_fraction() const { return wall_cells ? double(wall_near) / double(wall_cells) : 0.0; }
};

RemovalCheck check_moving_object_removal(const Log& log, const mapping::OccupancyOptions& opt);

}  // namespace tagalong::eval
