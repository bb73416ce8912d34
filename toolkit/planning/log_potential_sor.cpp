// Red-black successive over-relaxation in log space: the reference solver
// (Wray et al., IROS 2016, do Gauss-Seidel this way; we add over-relaxation).
//
// A cell's Gauss-Seidel value is U_gs = ln 4 - logsumexp(-U_neighbours),
// computed relative to the smallest neighbour so that nothing under- or
// overflows. Over-relaxation psi <- psi + omega (psi_gs - psi) becomes
// U <- U - log(1 + omega * expm1(U - U_gs)); where the cell is far from its
// Gauss-Seidel value (ahead of the front that spreads from the goal) the plain
// Gauss-Seidel value is taken instead (see the loop). Cells of one colour depend only on the
// other colour, so each half-sweep is split across OpenMP threads by rows.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <omp.h>

#include "core/error.hpp"
#include "planning/log_potential.hpp"

namespace tagalong::planning {

LogPotential solve_red_black_sor(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                                 SolveStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  LogPotential pot = goal_only_potential(mask, goal);
  const int w = mask.width, h = mask.height;
  const std::size_t gi = std::size_t(goal.y()) * w + goal.x();
  // Only the goal's component can become finite; restricting the sweep to it
  // keeps cut-off regions at +inf (their psi is exactly 0).
  const std::vector<int> comp = components(mask);
  std::vector<std::uint8_t> active(comp.size(), 0);
  std::size_t unknowns = 0;
  for (std::size_t i = 0; i < comp.size(); ++i)
    if (comp[i] == comp[gi] && i != gi) active[i] = 1, ++unknowns;

  const double omega = opts.sor_omega;
  const int threads = opts.threads > 0 ? opts.threads : omp_get_max_threads();
  double residual = kInf;
  long sweeps = 0;
  while (residual > opts.residual_tol) {
    if (sweeps >= opts.max_sweeps)
      throw RuntimeError("planning: red-black SOR did not reach residual " + std::to_string(opts.residual_tol) +
                         " in " + std::to_string(opts.max_sweeps) + " sweeps (at " + std::to_string(residual) + ")");
    // Plain Gauss-Seidel until the front from the goal has reached every
    // cell (all residuals below 1), then over-relaxation.
    const bool over_relax = omega != 1.0 && residual < 1.0;
    residual = 0;
    for (int colour = 0; colour < 2; ++colour) {
      double res_colour = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : res_colour)
      for (int iy = 0; iy < h; ++iy) {
        for (int ix = (iy + colour) & 1; ix < w; ix += 2) {
          const std::size_t i = std::size_t(iy) * w + ix;
          if (!active[i]) continue;
          const double g = gauss_seidel_value(mask, pot, ix, iy);
          if (g == kInf) continue;
          double& u = pot.u[i];
          if (u == kInf) {
            res_colour = kInf;
            u = g;
            continue;
          }
          const double a = u - g;  // ln(psi_gs / psi)
          res_colour = std::max(res_colour, std::abs(a));
          // Over-relax only once the cell is within a factor e of its
          // Gauss-Seidel value: psi cannot go negative in log space, and
          // over-relaxing the far-off values ahead of the front makes the
          // iteration cycle instead of converge.
          if (over_relax && std::abs(a) < 1.0) {
            const double f = 1.0 + omega * std::expm1(a);
            u = f > 0.05 ? u - std::log(f) : g;
          } else {
            u = g;
          }
        }
      }
      residual = std::max(residual, res_colour);
    }
    ++sweeps;
  }
  if (stats) {
    stats->solver = "red_black_sor";
    stats->iterations = sweeps;
    stats->unknowns = unknowns;
    stats->fell_back = false;
    stats->time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    stats->residual = max_residual(mask, pot);
  }
  return pot;
}

}  // namespace tagalong::planning
