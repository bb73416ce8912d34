#include "planning/gradient_path.hpp"

#include <cmath>
#include <optional>

namespace tagalong::planning {

namespace {

struct Interp {
  double value;
  Eigen::Vector2d grad;
};

// Bilinear U at p when the four centres around p are all reachable.
std::optional<Interp> interpolate(const LogPotential& pot, const Eigen::Vector2d& p) {
  const double qx = p.x() - 0.5, qy = p.y() - 0.5;
  const int i0 = int(std::floor(qx)), j0 = int(std::floor(qy));
  const double fx = qx - i0, fy = qy - j0;
  const double u00 = pot.at(i0, j0), u10 = pot.at(i0 + 1, j0), u01 = pot.at(i0, j0 + 1), u11 = pot.at(i0 + 1, j0 + 1);
  if (!(u00 < kInf && u10 < kInf && u01 < kInf && u11 < kInf)) return std::nullopt;
  Interp r;
  r.value = (1 - fx) * (1 - fy) * u00 + fx * (1 - fy) * u10 + (1 - fx) * fy * u01 + fx * fy * u11;
  r.grad = {(1 - fy) * (u10 - u00) + fy * (u11 - u01), (1 - fx) * (u01 - u00) + fx * (u11 - u10)};
  return r;
}

Eigen::Vector2i cell_of(const Eigen::Vector2d& p) { return {int(std::floor(p.x())), int(std::floor(p.y()))}; }
Eigen::Vector2d centre(const Eigen::Vector2i& c) { return {c.x() + 0.5, c.y() + 0.5}; }

// The segment stays where interpolation is defined (so at least half a cell
// from every blocked cell).
bool segment_interpolable(const LogPotential& pot, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = std::max(1, int(std::ceil((b - a).norm() / 0.1)));
  for (int k = 1; k <= n; ++k)
    if (!interpolate(pot, a + (b - a) * (double(k) / n))) return false;
  return true;
}

// Lowest 8-neighbour of c (no corner cutting), if strictly below `below`.
std::optional<Eigen::Vector2i> best_neighbour(const LogPotential& pot, const Eigen::Vector2i& c, double below) {
  std::optional<Eigen::Vector2i> best;
  double best_u = below;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      const int nx = c.x() + dx, ny = c.y() + dy;
      const double u = pot.at(nx, ny);
      if (!(u < best_u)) continue;
      if (dx && dy && (!pot.reachable(c.x() + dx, c.y()) || !pot.reachable(c.x(), c.y() + dy))) continue;
      best_u = u;
      best = Eigen::Vector2i(nx, ny);
    }
  return best;
}

}  // namespace

Descent descend(const FreeMask& mask, const LogPotential& pot, Eigen::Vector2d start, double step) {
  Descent d;
  d.points.push_back(start);
  const Eigen::Vector2d goal = centre(pot.goal);
  Eigen::Vector2d p = start;
  // V: the interpolated U where defined, else the cell's U; every step lowers it.
  auto V = [&](const Eigen::Vector2d& q) {
    const auto in = interpolate(pot, q);
    return in ? in->value : pot.at(cell_of(q).x(), cell_of(q).y());
  };
  if (!pot.reachable(cell_of(p).x(), cell_of(p).y())) return d;
  const long cap = 8 * long(mask.count_free()) + 1000;
  for (long it = 0; it < cap; ++it) {
    if ((p - goal).norm() <= 1.0) {
      if ((p - goal).norm() > 1e-9) d.points.push_back(goal);  // within one cell, same or adjacent free cell
      d.status = DescentStatus::Reached;
      return d;
    }
    const double v = V(p);
    if (const auto in = interpolate(pot, p)) {
      const double gn = in->grad.norm();
      if (gn > 0 && std::isfinite(gn)) {
        const Eigen::Vector2d q = p - (step / gn) * in->grad;
        const auto iq = interpolate(pot, q);
        if (iq && iq->value < v && segment_interpolable(pot, p, q)) {
          p = q;
          d.points.push_back(p);
          ++d.gradient_steps;
          continue;
        }
      }
      // Go to the lowest of the four surrounding centres (all reachable, so a
      // diagonal move between them cuts no corner).
      const double qx = p.x() - 0.5, qy = p.y() - 0.5;
      const int i0 = int(std::floor(qx)), j0 = int(std::floor(qy));
      Eigen::Vector2i best(i0, j0);
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di)
          if (pot.at(i0 + di, j0 + dj) < pot.at(best.x(), best.y())) best = {i0 + di, j0 + dj};
      if (pot.at(best.x(), best.y()) < v) {
        p = centre(best);
        d.points.push_back(p);
        ++d.neighbour_steps;
        continue;
      }
    }
    // Discrete step from the cell centre (first move there if off-centre,
    // which leaves V unchanged outside interpolation squares).
    const Eigen::Vector2i c = cell_of(p);
    if ((p - centre(c)).norm() > 1e-12) {
      if (interpolate(pot, p)) {
        // Inside an interpolation square with no lower corner: flat field.
        return d;
      }
      p = centre(c);
      d.points.push_back(p);
    }
    const auto nb = best_neighbour(pot, c, pot.at(c.x(), c.y()));
    if (!nb) return d;  // no strictly lower neighbour: the field is not converged here
    p = centre(*nb);
    d.points.push_back(p);
    ++d.neighbour_steps;
  }
  return d;
}

}  // namespace tagalong::planning
