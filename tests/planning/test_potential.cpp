#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include <doctest/doctest.h>

#include "planning/gradient_path.hpp"
#include "planning/log_potential.hpp"
#include "planning/log_potential_near_field.hpp"
#include "planning/plain_potential.hpp"
#include "planning/populated_buffer.hpp"

using namespace tagalong;
using namespace tagalong::planning;

// Every heap allocation of this test program, counted (the replaceable global
// operator new; the library's allocations come here too), so that a test can
// assert that a step allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
namespace {
// Heap allocations plus the solver's mmap'd work arrays (populated_buffer.hpp).
long allocations() { return g_allocations.load() + tagalong::planning::populated_allocations(); }
}  // namespace

namespace {
FreeMask all_free(int w, int h) {
  FreeMask m;
  m.width = w;
  m.height = h;
  m.free.assign(std::size_t(w) * h, 1);
  return m;
}
void block(FreeMask& m, int x, int y) { m.free[std::size_t(y) * m.width + x] = 0; }

// A disc of radius R around the centre cell (R + 1, R + 1).
FreeMask disc(int R) {
  const int n = 2 * R + 3, c = R + 1;
  FreeMask m = all_free(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (std::hypot(x - c, y - c) > R) block(m, x, y);
  return m;
}

// A w x h map with each cell a wall with probability `fraction` (seed
// `seed`), then cell `keep` freed (the goal). The multigrid tests use
// random_walls(90, 70, 0.25, 11, {10, 10}).
FreeMask random_walls(int w, int h, double fraction, unsigned seed, Eigen::Vector2i keep) {
  FreeMask m = all_free(w, h);
  std::mt19937 rng(seed);
  std::bernoulli_distribution wall(fraction);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (wall(rng)) block(m, x, y);
  m.free[std::size_t(keep.y()) * w + keep.x()] = 1;
  return m;
}

// Largest |psi - analytic| for 4 <= r <= R - 4. On the 5-point lattice the
// harmonic function with a unit point source is the potential kernel
// a(x) = (2/pi) ln|x| + (2 gamma + ln 8)/pi + O(|x|^-2) (Spitzer), so
// psi(x) = 1 - a(x) / a(R): the analytic a + b ln r with b = -(2/pi)/a(R).
double disc_error(const LogPotential& pot, int R) {
  const int n = 2 * R + 3, c = R + 1;
  const double kappa = (2 * 0.57721566490153286 + std::log(8.0)) / M_PI;
  const double aR = 2 / M_PI * std::log(double(R) + 0.5) + kappa;
  double worst = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double r = std::hypot(x - c, y - c);
      if (r < 4 || r > R - 4) continue;
      worst = std::max(worst, std::abs(std::exp(-pot.at(x, y)) - (1 - (2 / M_PI * std::log(r) + kappa) / aR)));
    }
  return worst;
}
}  // namespace

TEST_CASE("potential of a disc around a point goal is the lattice Green's function a + b ln r") {
  const int R = 60;
  SolveStats st;
  const LogPotential pot = solve_direct(disc(R), {R + 1, R + 1}, &st);
  CHECK(st.residual < 1e-9);
  CHECK(disc_error(pot, R) < 0.01);
}

TEST_CASE("a one-cell-wide corridor of 3000 cells: plain double SOR stalls, the log potential reaches the goal") {
  const int len = 3000;
  FreeMask m = all_free(len + 2, 3);
  for (int x = 0; x < len + 2; ++x) block(m, x, 0), block(m, x, 2);
  block(m, 0, 1);
  block(m, len + 1, 1);
  const Eigen::Vector2i goal(1, 1), start(len, 1);

  const PlainPotential plain = solve_plain_sor(m, goal);
  CHECK(plain.at(start.x(), start.y()) == 1.0);  // exactly: no gradient left
  const PlainDescent pd = descend_plain(m, plain, start, goal);
  CHECK_FALSE(pd.reached);
  CHECK(pd.steps < 100);

  const LogPotential pot = solve_direct(m, goal);
  // In a 1-wide corridor psi shrinks by 2 - sqrt 3 per cell (psi_{i+1} + psi_{i-1} = 4 psi_i).
  // (Measured away from both ends, where the reflected solution r^-i matters.)
  const double rate = (pot.at(2001, 1) - pot.at(101, 1)) / (2001 - 101);
  CHECK(rate == doctest::Approx(-std::log(2 - std::sqrt(3.0))).epsilon(1e-9));
  CHECK(pot.at(start.x(), start.y()) > 3000);  // psi ~ 1e-1700: far below any double
  const Descent d = descend(m, pot, {start.x() + 0.5, 1.5});
  REQUIRE(d.status == DescentStatus::Reached);
  CHECK((d.points.back() - Eigen::Vector2d(1.5, 1.5)).norm() <= 1.0);
}

TEST_CASE("a serpentine maze: red-black SOR and the direct solve agree, and the descent reaches the goal") {
  // 1-wide corridors joined at alternate ends: a path of ~1800 cells.
  const int w = 61, h = 61;
  FreeMask m = all_free(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1 || y % 2 == 0) block(m, x, y);
  for (int y = 2; y < h - 1; y += 2) m.free[std::size_t(y) * w + ((y / 2) % 2 ? w - 2 : 1)] = 1;
  const Eigen::Vector2i goal(1, 1), start(1, h - 2);
  SolveStats sd, ss;
  const LogPotential direct = solve_direct(m, goal, &sd);
  PlanningOptions o;
  o.residual_tol = 1e-10;
  const LogPotential sor = solve_red_black_sor(m, goal, o, &ss);
  CHECK(ss.residual <= 1e-10);
  CHECK(sd.unknowns == ss.unknowns);
  double worst = 0;
  for (std::size_t i = 0; i < direct.u.size(); ++i)
    if (direct.u[i] < kInf) worst = std::max(worst, std::abs(direct.u[i] - sor.u[i]) / direct.u[i]);
    else CHECK(sor.u[i] == kInf);
  CHECK(worst < 1e-6);
  CHECK(direct.at(start.x(), start.y()) > 745);  // psi < 2^-1074: zero even as a denormal double
  const Descent d = descend(m, direct, {start.x() + 0.5, start.y() + 0.5});
  CHECK(d.status == DescentStatus::Reached);
}

TEST_CASE("residual is the relative Laplace residual and both solvers stop below the stated tolerance") {
  const FreeMask m = random_walls(48, 40, 0.2, 7, {5, 5});
  PlanningOptions o;
  o.residual_tol = 1e-7;
  SolveStats ss, sd;
  const LogPotential sor = solve_red_black_sor(m, {5, 5}, o, &ss);
  const LogPotential dir = solve_direct(m, {5, 5}, &sd);
  CHECK(ss.residual <= 1e-7);
  CHECK(sd.residual < 1e-10);
  CHECK(max_residual(m, sor) == doctest::Approx(ss.residual));
  // Hand check of one cell: psi = mean of its four neighbours' psi.
  for (int y = 1; y < m.height - 1; ++y)
    for (int x = 1; x < m.width - 1; ++x) {
      if (!m.is_free(x, y) || dir.at(x, y) == kInf || (x == 5 && y == 5)) continue;
      const double s = std::exp(-dir.at(x + 1, y)) + std::exp(-dir.at(x - 1, y)) + std::exp(-dir.at(x, y + 1)) +
                       std::exp(-dir.at(x, y - 1));
      CHECK(s / 4 == doctest::Approx(std::exp(-dir.at(x, y))).epsilon(1e-9));
      y = m.height;  // one cell is enough
      break;
    }
}

TEST_CASE("work-list warm re-solve after new obstacles equals a full solve") {
  FreeMask m = all_free(60, 50);
  for (int x = 0; x < 60; ++x) block(m, x, 0), block(m, x, 49);
  for (int y = 0; y < 50; ++y) block(m, 0, y), block(m, 59, y);
  for (int y = 0; y < 35; ++y) block(m, 30, y);  // a wall with a gap at the top
  PlanningOptions o;
  o.solver = SolverKind::Direct;  // the work list; the multigrid re-solve is tested below
  o.residual_tol = 1e-10;
  o.resolve_budget_per_cell = 1e6;
  LogPotential pot = solve_direct(m, {5, 5});
  auto worst_diff = [&](const LogPotential& a) {
    const LogPotential full = solve_direct(m, {5, 5});
    double worst = 0;
    for (std::size_t i = 0; i < full.u.size(); ++i) {
      if (full.u[i] == kInf) {
        CHECK(a.u[i] == kInf);
        continue;
      }
      worst = std::max(worst, std::abs(full.u[i] - a.u[i]));
    }
    return worst;
  };
  // A small block in the left room, near the goal: a local change.
  std::vector<Eigen::Vector2i> added;
  for (int y = 8; y < 11; ++y)
    for (int x = 8; x < 11; ++x) {
      block(m, x, y);
      added.emplace_back(x, y);
    }
  const SolveStats st = resolve_warm(m, added, o, pot);
  CHECK_FALSE(st.fell_back);
  CHECK(st.residual <= 1e-10);
  CHECK(worst_diff(pot) < 1e-6);
  // A block in the gap changes the flux into the whole right room: the
  // work list gives up within its budget and the result is a full solve.
  added.clear();
  for (int y = 38; y < 42; ++y)
    for (int x = 28; x < 33; ++x) {
      block(m, x, y);
      added.emplace_back(x, y);
    }
  PlanningOptions tight = o;
  tight.resolve_budget_per_cell = 5;
  const SolveStats st2 = resolve_warm(m, added, tight, pot);
  CHECK(st2.fell_back);
  CHECK(worst_diff(pot) < 1e-9);
  // Closing the gap cuts the right half off: a clean no-path, not a hang.
  added.clear();
  for (int y = 35; y < 49; ++y) {
    block(m, 30, y);
    added.emplace_back(30, y);
  }
  resolve_warm(m, added, o, pot);
  CHECK(pot.at(50, 10) == kInf);
  CHECK(pot.at(10, 40) < kInf);
}

// ---- The multigrid Newton solver (the planner's default) ----

namespace {
// max |a - b| / max(1, b) over cells, and whether the finite sets agree.
double rel_diff(const LogPotential& a, const LogPotential& b, bool& same_support) {
  double worst = 0;
  same_support = true;
  for (std::size_t i = 0; i < b.u.size(); ++i) {
    if ((a.u[i] == kInf) != (b.u[i] == kInf)) same_support = false;
    else if (b.u[i] < kInf) worst = std::max(worst, std::abs(a.u[i] - b.u[i]) / std::max(1.0, b.u[i]));
  }
  return worst;
}
}  // namespace

TEST_CASE("multigrid: the disc's analytic potential, equal to the direct solve, stopping at the stated residual") {
  const int R = 60, c = R + 1;
  const FreeMask m = disc(R);
  PlanningOptions o;
  o.residual_tol = 1e-8;
  SolveStats st;
  const LogPotential pot = solve_multigrid(m, {c, c}, o, &st);
  CHECK(st.solver == "multigrid");
  CHECK(st.residual <= 1e-8);
  CHECK(max_residual(m, pot) == doctest::Approx(st.residual).epsilon(1e-6));
  CHECK(disc_error(pot, R) < 0.01);
  bool same = false;
  CHECK(rel_diff(pot, solve_direct(m, {c, c}), same) < 1e-6);
  CHECK(same);
}

TEST_CASE("multigrid on a map small enough for one level (the coarsest solve is level 0) equals the direct solve") {
  // 9 x 9 free cells with a wall: fewer unknowns than the coarsest level's
  // size, so the hierarchy is level 0 alone and its dense LU solves it.
  FreeMask m = all_free(9, 9);
  for (int y = 0; y < 7; ++y) block(m, 4, y);
  SolveStats st;
  const LogPotential pot = solve_multigrid(m, {1, 1}, PlanningOptions{}, &st);
  CHECK(st.residual <= 1e-6);
  CHECK(max_residual(m, pot) <= 1e-6);
  bool same = false;
  CHECK(rel_diff(pot, solve_direct(m, {1, 1}), same) < 1e-6);
  CHECK(same);
}

TEST_CASE("multigrid: the 3000-cell one-wide corridor decays at -ln(2 - sqrt 3) per cell and the descent arrives") {
  const int len = 3000;
  FreeMask m = all_free(len + 2, 3);
  for (int x = 0; x < len + 2; ++x) block(m, x, 0), block(m, x, 2);
  block(m, 0, 1);
  block(m, len + 1, 1);
  SolveStats st;
  const LogPotential pot = solve_multigrid(m, {1, 1}, PlanningOptions{}, &st);
  CHECK(st.residual <= 1e-6);
  const double rate = (pot.at(2001, 1) - pot.at(101, 1)) / (2001 - 101);
  CHECK(rate == doctest::Approx(-std::log(2 - std::sqrt(3.0))).epsilon(1e-9));
  CHECK(pot.at(len, 1) > 3000);
  const Descent d = descend(m, pot, {len + 0.5, 1.5});
  REQUIRE(d.status == DescentStatus::Reached);
}

TEST_CASE("multigrid: a serpentine maze and a random-wall map equal the direct solve; thread count changes nothing") {
  const int w = 61, h = 61;
  FreeMask maze = all_free(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1 || y % 2 == 0) block(maze, x, y);
  for (int y = 2; y < h - 1; y += 2) maze.free[std::size_t(y) * w + ((y / 2) % 2 ? w - 2 : 1)] = 1;
  const FreeMask rnd = random_walls(90, 70, 0.25, 11, {10, 10});
  for (auto [mask, goal] : {std::pair{maze, Eigen::Vector2i(1, 1)}, std::pair{rnd, Eigen::Vector2i(10, 10)}}) {
    PlanningOptions o;
    o.residual_tol = 1e-10;
    o.threads = 1;
    SolveStats st;
    const LogPotential mg = solve_multigrid(mask, goal, o, &st);
    CHECK(st.residual <= 1e-10);
    bool same = false;
    CHECK(rel_diff(mg, solve_direct(mask, goal), same) < 1e-8);
    CHECK(same);  // the same cells are unreachable (+inf)
    o.threads = 2;
    CHECK(solve_multigrid(mask, goal, o).u == mg.u);  // bit for bit
  }
  const LogPotential pm = solve_multigrid(maze, {1, 1}, PlanningOptions{});
  CHECK(pm.at(1, h - 2) > 745);  // beyond any double's range as psi
  CHECK(descend(maze, pm, {1.5, h - 1.5}).status == DescentStatus::Reached);
}

TEST_CASE("multigrid warm re-solve after new obstacles equals a full solve, including a cut-off region") {
  FreeMask m = all_free(60, 50);
  for (int x = 0; x < 60; ++x) block(m, x, 0), block(m, x, 49);
  for (int y = 0; y < 50; ++y) block(m, 0, y), block(m, 59, y);
  for (int y = 0; y < 35; ++y) block(m, 30, y);
  PlanningOptions o;
  o.residual_tol = 1e-10;
  LogPotential pot = solve_multigrid(m, {5, 5}, o);
  REQUIRE(pot.solver_cache);
  auto check_equal_full = [&] {
    bool same = false;
    CHECK(rel_diff(pot, solve_direct(m, {5, 5}), same) < 1e-8);
    CHECK(same);
  };
  std::vector<Eigen::Vector2i> added;
  for (int y = 38; y < 42; ++y)  // in the gap: the flux into the whole right room changes
    for (int x = 28; x < 33; ++x) {
      block(m, x, y);
      added.emplace_back(x, y);
    }
  const SolveStats st = resolve_multigrid(m, added, o, pot);
  CHECK(st.solver == "multigrid_warm");
  CHECK_FALSE(st.fell_back);
  CHECK(st.residual <= 1e-10);
  check_equal_full();
  // The phase times: a re-solve keeps the guess and the hierarchy (none
  // counted), its iterations took time, and the phases fit in the whole.
  CHECK(st.guess_ms == 0);
  CHECK(st.setup_ms == 0);
  CHECK(st.linear_iterations > 0);
  CHECK(st.newton_ms + st.linear_ms > 0);
  CHECK(st.newton_ms + st.linear_ms <= st.time_ms);
  {
    SolveStats cold;
    solve_multigrid(m, {5, 5}, o, &cold);
    CHECK(cold.guess_ms > 0);
    CHECK(cold.setup_ms > 0);
    CHECK(cold.linear_rounds > 0);  // the default linear form finished it
    CHECK(cold.linear_ms > 0);
    CHECK(cold.guess_ms + cold.setup_ms + cold.newton_ms + cold.linear_ms <= cold.time_ms);
  }
  added.clear();
  for (int y = 35; y < 49; ++y) {  // close the gap: the right half is cut off
    if (m.is_free(30, y)) added.emplace_back(30, y);
    block(m, 30, y);
  }
  o.solver = SolverKind::Multigrid;
  const SolveStats st2 = resolve_warm(m, added, o, pot);  // dispatches to the multigrid re-solve
  CHECK(st2.solver == "multigrid_warm");
  CHECK(pot.at(50, 10) == kInf);
  CHECK(pot.at(10, 40) < kInf);
  check_equal_full();
  // A potential without the kept hierarchy (e.g. from the direct solver) gets a full solve.
  LogPotential bare = solve_direct(m, {5, 5});
  const SolveStats st3 = resolve_multigrid(m, {}, o, bare);
  CHECK(st3.fell_back);
  CHECK(st3.residual <= 1e-10);
}

TEST_CASE("multigrid's linear form: the same potential as Newton alone, a Newton fallback when it cannot converge") {
  // The random-wall map of the test above and the disc: the linear form
  // (the default) must be kept, not fall back, and agree with Newton to the
  // end and with the direct solve.
  const FreeMask rnd = random_walls(90, 70, 0.25, 11, {10, 10});
  const int R = 60;
  for (auto [mask, goal] : {std::pair{rnd, Eigen::Vector2i(10, 10)}, std::pair{disc(R), Eigen::Vector2i(R + 1, R + 1)}}) {
    PlanningOptions o;
    o.residual_tol = 1e-9;
    SolveStats lin, nwt, fb;
    const LogPotential a = solve_multigrid(mask, goal, o, &lin);
    CHECK(lin.linear_rounds >= 1);
    CHECK(lin.residual <= 1e-9);
    CHECK(max_residual(mask, a) <= 1e-9);
    o.multigrid_method = MultigridMethod::Newton;
    const LogPotential b = solve_multigrid(mask, goal, o, &nwt);
    CHECK(nwt.linear_rounds == 0);
    // Both against the direct solve (residual ~1e-13). A residual r bounds
    // the error by r times the walk's expected exit time (up to R^2 = 3600 on
    // the disc), so where each iteration stops below 1e-9 moves the field by
    // up to ~1e-8 (measured 3e-12 .. 1.6e-8); 100 r still catches a wrong field.
    bool same = false;
    const LogPotential exact = solve_direct(mask, goal);
    CHECK(rel_diff(a, exact, same) < 100 * o.residual_tol);
    CHECK(same);
    CHECK(rel_diff(b, exact, same) < 100 * o.residual_tol);
    CHECK(same);
    // One BiCGStab iteration cannot meet the linear form's per-cell test:
    // Newton finishes, to the same residual and the same field.
    o.multigrid_method = MultigridMethod::Linear;
    o.linear_max_iterations = 1;
    const LogPotential c = solve_multigrid(mask, goal, o, &fb);
    CHECK(fb.linear_rounds == 0);
    CHECK(fb.residual <= 1e-9);
    CHECK(rel_diff(c, b, same) < 1e-8);
  }
}

TEST_CASE("multigrid: a kept cache reused for another map gives the same field bit for bit") {
  // Caches of dropped potentials are reused (their buffers keep their
  // capacity); nothing of the previous map may leak into the next solve.
  FreeMask big = all_free(120, 90), small = disc(20);
  for (int y = 10; y < 80; ++y) block(big, 60, y);
  const LogPotential first = solve_multigrid(big, {5, 5}, PlanningOptions{});
  const std::vector<double> u_first = first.u;
  {
    const LogPotential a = solve_multigrid(small, {21, 21}, PlanningOptions{});
    const LogPotential b = solve_multigrid(big, {100, 80}, PlanningOptions{});
    CHECK(a.reachable(21, 30));
    CHECK(b.reachable(5, 5));
  }
  const LogPotential again = solve_multigrid(big, {5, 5}, PlanningOptions{});  // from a reused cache
  CHECK(again.u == u_first);
  // and the re-solve on a reused cache still equals a full solve
  LogPotential pot = solve_multigrid(small, {21, 21}, PlanningOptions{});
  FreeMask s2 = small;
  std::vector<Eigen::Vector2i> added;
  for (int x = 18; x < 25; ++x) block(s2, x, 26), added.emplace_back(x, 26);
  const SolveStats st = resolve_multigrid(s2, added, PlanningOptions{}, pot);
  CHECK(st.residual <= 1e-6);
  bool same = false;
  CHECK(rel_diff(pot, solve_direct(s2, {21, 21}), same) < 1e-5);
  CHECK(same);
}

TEST_CASE("multigrid: a planner's later solves reuse its buffers, and a re-solve allocates nothing") {
  const Eigen::Vector2i goal{10, 10};
  const FreeMask m = random_walls(90, 70, 0.25, 11, goal);
  const PlanningOptions o;
  LogPotential pot;
  const long before_first = allocations();
  solve_multigrid_into(m, goal, o, pot);  // the first solve allocates its buffers...
  CHECK(allocations() > before_first);  // ...which the counter sees (the test can fail)
  const std::vector<double> u_first = pot.u;
  const double* storage = pot.u.data();
  const long before_second = allocations();
  solve_multigrid_into(m, goal, o, pot);  // same map size: its own buffers again
  CHECK(allocations() == before_second);
  CHECK(pot.u.data() == storage);
  CHECK(pot.u == u_first);  // bit for bit: nothing of the first solve leaks in
  // A copy shares the hierarchy: solving into the copy must leave the original's alone.
  LogPotential copy = pot;
  solve_multigrid_into(m, {80, 60}, o, copy);
  CHECK(copy.solver_cache != pot.solver_cache);
  // Re-solve after a new obstacle: no heap allocation, and the full solve's field.
  FreeMask m2 = m;
  std::vector<Eigen::Vector2i> added;
  for (int y = 20; y < 23; ++y)
    for (int x = 30; x < 33; ++x)
      if (m2.is_free(x, y)) block(m2, x, y), added.emplace_back(x, y);
  REQUIRE_FALSE(added.empty());
  const long before_resolve = allocations();
  const SolveStats st = resolve_multigrid(m2, added, o, pot);
  CHECK(allocations() == before_resolve);
  CHECK(st.solver == "multigrid_warm");
  CHECK(st.residual <= o.residual_tol);
  bool same = false;
  CHECK(rel_diff(pot, solve_direct(m2, goal), same) < 1e-5);
  CHECK(same);
}

namespace {
// 70 x 40, walled, goal (5, 20); a wall x in [40, 49] with a tunnel 3 cells
// wide (y 18-20) into the pocket x in [50, 68]. narrow_tunnel() blocks the
// tunnel's outer rows: 1 wide, 10 long, so U in the pocket rises by nats
// (phi = psi_new / psi_old is tiny there).
FreeMask tunnel_map() {
  FreeMask m = all_free(70, 40);
  for (int x = 0; x < 70; ++x) block(m, x, 0), block(m, x, 39);
  for (int y = 0; y < 40; ++y) block(m, 0, y), block(m, 69, y);
  for (int x = 40; x < 50; ++x)
    for (int y = 0; y < 40; ++y)
      if (y < 18 || y > 20) block(m, x, y);
  return m;
}
std::vector<Eigen::Vector2i> narrow_tunnel(FreeMask& m) {
  std::vector<Eigen::Vector2i> added;
  for (int x = 40; x < 50; ++x)
    for (int y : {18, 20}) block(m, x, y), added.emplace_back(x, y);
  return added;
}
}  // namespace

TEST_CASE("relax_above: log-space Gauss-Seidel around new cells reaches the direct solve; loose, every residual below its tolerance") {
  const Eigen::Vector2i goal{5, 20};
  FreeMask m = tunnel_map();
  const LogPotential before = solve_direct(m, goal);
  const std::vector<Eigen::Vector2i> added = narrow_tunnel(m);
  const LogPotential exact = solve_direct(m, goal);
  std::vector<std::uint8_t> flags(m.free.size(), 0);
  for (std::size_t i = 0; i < flags.size(); ++i) flags[i] = m.free[i];  // one component: every free cell
  std::vector<int> ring(m.count_free());
  auto fresh = [&] {
    LogPotential p = before;
    for (const auto& c : added) p.u[std::size_t(c.y()) * m.width + c.x()] = kInf;
    return p;
  };
  // Tight: the relaxation alone is the solve (Gauss-Seidel converges), the
  // flags are left as found.
  LogPotential tight = fresh();
  const RelaxStats rt = relax_above(m, added, 1e-12, 1e9, flags.data(), ring.data(), ring.size(), tight);
  CHECK_FALSE(rt.exhausted);
  CHECK(rt.updates > long(m.count_free()));  // the change reaches the whole map
  bool same = false;
  CHECK(rel_diff(tight, exact, same) < 1e-8);
  CHECK(same);
  for (std::size_t i = 0; i < flags.size(); ++i) REQUIRE(flags[i] == m.free[i]);
  // Loose: the cells it never reached kept their (converged) residual, so
  // the whole map's residual is below the loose tolerance; and it is cheap.
  LogPotential loose = fresh();
  CHECK(max_residual(m, loose) > 0.5);  // the new cells' neighbours are far off at first
  const RelaxStats rl = relax_above(m, added, 0.1, 1e9, flags.data(), ring.data(), ring.size(), loose);
  CHECK_FALSE(rl.exhausted);
  CHECK(rl.updates < long(m.count_free()));
  CHECK(max_residual(m, loose) <= 0.1);
  CHECK(rl.residual <= 0.1);
  // A budget: stops after it, flags restored.
  LogPotential capped = fresh();
  const RelaxStats rc = relax_above(m, added, 1e-12, 5, flags.data(), ring.data(), ring.size(), capped);
  CHECK(rc.exhausted);
  CHECK(rc.updates == 5);
  for (std::size_t i = 0; i < flags.size(); ++i) REQUIRE(flags[i] == m.free[i]);
}

TEST_CASE("multigrid re-solve: a block that narrows a pocket's tunnel (U behind it up by nats) takes the near field and the linear form") {
  const Eigen::Vector2i goal{5, 20};
  FreeMask m = tunnel_map();
  PlanningOptions o;
  o.residual_tol = 1e-9;
  LogPotential pot = solve_multigrid(m, goal, o);
  LogPotential pot1 = solve_multigrid(m, goal, [&] { PlanningOptions t = o; t.threads = 1; return t; }());
  REQUIRE(pot1.u == pot.u);
  const double u_pocket_before = pot.at(60, 20);
  FreeMask m_fb = m;
  LogPotential pot_fb = solve_multigrid(m_fb, goal, o);
  const std::vector<Eigen::Vector2i> added = narrow_tunnel(m);
  narrow_tunnel(m_fb);
  const LogPotential exact = solve_direct(m, goal);
  REQUIRE(exact.at(60, 20) - u_pocket_before > 5);  // phi < e^-5 in the pocket: the hard case for the linear form
  o.threads = 2;
  const SolveStats st = resolve_multigrid(m, added, o, pot);
  CHECK(st.solver == "multigrid_warm");
  CHECK_FALSE(st.fell_back);
  CHECK(st.iterations == 0);  // no Newton step: the near field, then the linear form
  CHECK(st.linear_rounds >= 1);
  CHECK(st.residual <= o.residual_tol);
  CHECK(max_residual(m, pot) <= o.residual_tol);
  bool same = false;
  CHECK(rel_diff(pot, exact, same) < 100 * o.residual_tol);
  CHECK(same);
  // The same bits on one thread.
  o.threads = 1;
  resolve_multigrid(m, added, o, pot1);
  CHECK(pot1.u == pot.u);
  // Fallback: a linear form that cannot converge (one BiCGStab iteration)
  // hands over to a full solve on the new map, to the same field.
  o.resolve_linear_max_iterations = 1;
  const SolveStats fb = resolve_multigrid(m_fb, added, o, pot_fb);
  CHECK(fb.fell_back);
  CHECK(fb.fallback_reason.find("near field") != std::string::npos);
  CHECK(fb.solver == "multigrid");
  CHECK(fb.residual <= o.residual_tol);
  CHECK(max_residual(m_fb, pot_fb) <= o.residual_tol);
  CHECK(rel_diff(pot_fb, exact, same) < 100 * o.residual_tol);
  CHECK(same);
  // And with the near field off: Newton first, the same field.
  LogPotential pot_nf = solve_multigrid(tunnel_map(), goal, o);
  o.resolve_near_field_residual = 0;
  const SolveStats nf = resolve_multigrid(m, added, o, pot_nf);
  CHECK(nf.iterations > 0);
  CHECK(rel_diff(pot_nf, exact, same) < 100 * o.residual_tol);
}
