// The fast solver: Newton's method on the log-space equation, each Newton
// step solved by BiCGStab preconditioned with an aggregation multigrid
// K-cycle.
//
// Why this keeps the log-space property: we never form psi. The equation is
//     F_x(U) = U_x - ln 4 + ln sum_{n ~ x} exp(-U_n) = 0
// (the Gauss-Seidel residual of log_potential.hpp). Its Jacobian is
//     J = I - Pi,   Pi_xn = exp(-U_n) / sum_m exp(-U_m),
// a row-substochastic matrix: every entry is in [0, 1] whatever U is, so the
// linear algebra is well scaled on any map, including a 10^6-cell maze where
// psi is 10^-500000. F is convex in U and J is an M-matrix, so Newton's method
// converges monotonically from above after its first step (Ortega and
// Rheinboldt, 13.3.4); in practice it takes a handful of steps from the
// initial guess below.
//
// Initial guess: one pass over the cells in breadth-first order from the goal.
// A cell with k already-valued neighbours (log-mean-exp Ubar) and m not yet
// valued free neighbours gets psi = psibar (2 - sqrt(4 - m k)) / m, the value
// for which the unvalued neighbours, assumed to decay by the same ratio,
// satisfy the 5-point equation. It is exact in a one-cell corridor
// (ratio 2 - sqrt 3) and flat (ratio 1) in an open room, so the guess is good
// to O(1) in U where psi spans thousands of orders of magnitude.
//
// Multigrid: aggregates are the 4-connected free components of each 2x2 block
// (then of 2x2 blocks of aggregates, and so on; 4x4 blocks where 2x2 ones
// would not halve a level twice over, see build), so one-cell walls and
// corridors are respected at every level. Why components and not the blocks
// themselves (which would make the aggregates implicit in the coordinates):
// measured on maze512-1-0, whole-block aggregates cross walls and Newton no
// longer converges (its residual grows from 0.05 to 18 in 27 steps). The coarse operators are Galerkin
// products R J P with piecewise-constant P and R = P^T: one O(nnz) scatter per
// level and Newton step, through an index map built once per map. Piecewise
// constants are the right coarse space in log space: J's rows sum to zero
// away from the goal (adding a constant to U changes no Gauss-Seidel value),
// so constants are J's near-null vectors on every aggregate, and every coarse
// level stays a (weakly diagonally dominant) M-matrix. (The psi-space
// similarity transform P' = D^-1 P D_c with D = diag(psi) would make the
// coarse basis exp(U_i - U_rep), not constant along corridors, and its
// restriction entries exp(U_rep - U_i) overflow on coarse maze aggregates
// whose U spans thousands; so we do not use it.) Smoother: forward /
// backward Gauss-Seidel in the order of increasing U (downstream of the goal,
// which along corridors nearly solves the one-sided coupling in one pass).
// Cycle: a K-cycle (Notay and Vassilevski 2008): on each coarse level two
// cycles combined by a minimal-residual step, which keeps plain aggregation's
// convergence independent of the number of levels. It replaced a W-cycle,
// which stalled on mazes (MovingAI maze512-1-0: 53 BiCGStab
// iterations with the V-cycle fallback, 4 with the K-cycle). BiCGStab around
// it; inexact Newton with one BiCGStab iteration per step (more, cheaper
// steps beat fewer accurate ones). Only the evaluation of F and J (one exp
// per cell and one log per row, vectorised, see simd_exp_log.hpp; one
// parallel region per Newton step) runs on OpenMP threads; each row is
// independent and the max-reduction is order-free, so the result does not
// depend on the thread count. Everything else is
// sequential: Gauss-Seidel because its order is the point, the vector work
// because it is memory-bound and, on a shared 2-core machine, the barriers of
// dozens of small parallel loops per cycle cost more than they saved
// (measured: 2 threads 3.2 s CPU against 1 thread 0.83 s at load 11).
//
// The hierarchy is kept with the potential (LogPotential::solver_cache), so a
// re-solve after new obstacles reuses it: blocked or cut-off cells become
// identity rows (their U is +inf and their weight in every neighbour's row
// exp(-inf) = 0), and Newton starts from the previous U.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <omp.h>
#include <memory>
#include <mutex>
#include <queue>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "core/error.hpp"
#include "planning/log_potential.hpp"
#include "planning/log_potential_near_field.hpp"
#include "planning/populated_buffer.hpp"
#include "planning/simd_exp_log.hpp"

namespace tagalong::planning {

namespace {

constexpr double kLn4 = 1.3862943611198906;

// The solver's work arrays: pages present from the start (see populated_buffer.hpp).
template <class T>
using Buf = PopulatedVector<T>;

struct Level {
  int n = 0;
  Buf<int> ptr, diag;  // CSR; diag[i] = position of (i, i)
  std::vector<int> col;  // grown by push_back (see populated_buffer.hpp)
  Buf<double> val, inv_diag;
  // Coarse levels as the cycle sees them: the off-diagonal entries in float
  // and the diagonal in double. A row's first kHead off-diagonal entries are
  // in a fixed-width block (ecol/evals; the row itself with weight 0 where it
  // has fewer), the rest in a CSR (optr/ocol/oval, empty for most rows).
  // Why: the smoother and the product are latency-bound, and a row loop of
  // 2-8 entries mispredicts its exit on nearly every row (perf: the loop's
  // compare and increment held half the samples). Measured against the CSR
  // loops (--threads 1, alternated): a solve with buffers reused 350-373 ->
  // 277-299 ms CPU on rooms/8room_000, 368-389 -> 338-385 on random512-10-0.
  // The entries keep their CSR order, so the sums are the same bits as the
  // CSR loop's. Level 0 uses MultigridCache::fine instead.
  static constexpr int kHead = 4;
  Buf<int> ecol;
  Buf<float> evals;
  Buf<int> optr;
  std::vector<int> ocol;  // grown by push_back
  Buf<float> oval;
  Buf<double> dval;
  Buf<int> agg;             // node -> node of the next level
  Buf<int> cmap;            // nnz -> nnz of the next level (Galerkin scatter)
  Buf<int> bx, by;          // block coordinates at this level
  Buf<double> x, b, y, w1, v2, w2, b0;   // scratch
};

// TAGALONG_MG_TRACE=1 in the environment prints each Newton step to stderr.
bool trace_enabled() {
  static const bool on = std::getenv("TAGALONG_MG_TRACE") != nullptr;
  return on;
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Parallel loops only pay on the finer levels.
constexpr int kParallelRows = 16384;

double dot(const Buf<double>& a, const Buf<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

int find_root(Buf<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Integer work arrays of the set-up, kept with the cache (see MultigridCache).
// Three arrays, each reused for successive jobs (fresh pages cost more than
// the set-up's arithmetic): parent, then child; buf as id_of_root, then fill,
// then pos (see coarsen).
struct SetupScratch {
  Buf<int> parent, cptr, buf;
};

// Level l >= 1's rows as coarsen() reads them: CSR.
struct CsrRows {
  const Level& f;
  int nnz() const { return f.ptr[f.n]; }
  template <class Fn>
  void row(int i, Fn fn) const {
    for (int p = f.ptr[i]; p < f.ptr[i + 1]; ++p) fn(p, f.col[p]);
  }
};

// Aggregates of `f` (components of each 2x2 block of its nodes) and the
// coarse level's sparsity with the nnz map, into `c` (whose vectors are
// reused: clear() and assign() keep their capacity). `rows` gives f's
// pattern: row(i, fn) calls fn(p, j) for the entries p (positions in f's
// value array, contiguous from 0 to nnz()) of row i, j their columns.
template <class Rows>
void coarsen(Level& f, Level& c, SetupScratch& sc, int shift, const Rows& rows) {
  Buf<int>& parent = sc.parent;
  parent.resize(f.n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < f.n; ++i)
    rows.row(i, [&](int, int j) {
      if (j == i || (f.bx[i] >> shift) != (f.bx[j] >> shift) || (f.by[i] >> shift) != (f.by[j] >> shift)) return;
      const int a = find_root(parent, i), b = find_root(parent, j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    });
  c.n = 0;
  c.bx.clear();
  c.by.clear();
  c.col.clear();
  f.agg.assign(f.n, -1);
  Buf<int>& id_of_root = sc.buf;
  id_of_root.assign(f.n, -1);
  for (int i = 0; i < f.n; ++i) {
    const int r = find_root(parent, i);
    if (id_of_root[r] < 0) {
      id_of_root[r] = c.n++;
      c.bx.push_back(f.bx[i] >> shift);
      c.by.push_back(f.by[i] >> shift);
    }
    f.agg[i] = id_of_root[r];
  }
  // Children of each aggregate (a counting sort), then each aggregate's
  // coarse neighbours from its children's rows, in the order they are first
  // met (a marker per coarse node instead of sorting each row: linear in
  // nnz; the order is a function of the fine level's, so deterministic).
  Buf<int>&cptr = sc.cptr, &child = sc.parent, &fill = sc.buf;  // parent and id_of_root are dead
  cptr.assign(c.n + 1, 0);
  child.resize(f.n);
  for (int i = 0; i < f.n; ++i) ++cptr[f.agg[i] + 1];
  for (int I = 0; I < c.n; ++I) cptr[I + 1] += cptr[I];
  fill.assign(cptr.begin(), cptr.end() - 1);
  for (int i = 0; i < f.n; ++i) child[fill[f.agg[i]]++] = i;
  c.ptr.assign(c.n + 1, 0);
  c.diag.assign(c.n, -1);
  c.col.reserve(rows.nnz() / 2);
  f.cmap.resize(rows.nnz());
  Buf<int>& pos = sc.buf;  // coarse node -> its position in the current row, or < the row's start
  pos.assign(c.n, -1);
  for (int I = 0; I < c.n; ++I) {
    const int base = int(c.col.size());
    for (int q = cptr[I]; q < cptr[I + 1]; ++q)
      rows.row(child[q], [&](int p, int j) {
        const int J = f.agg[j];
        if (pos[J] < base) {
          pos[J] = int(c.col.size());
          if (J == I) c.diag[I] = pos[J];
          c.col.push_back(J);
        }
        f.cmap[p] = pos[J];
      });
    c.ptr[I + 1] = int(c.col.size());
  }
  c.val.assign(c.col.size(), 0.0);
}

// Coarse levels (l >= 1) only: they use the float off-diagonal copy.
void gauss_seidel(Level& L, bool forward) {
  constexpr int H = Level::kHead;
  const int* ec = L.ecol.data();
  const float* ev = L.evals.data();
  double* x = L.x.data();
  for (int k = 0; k < L.n; ++k) {
    const int i = forward ? k : L.n - 1 - k;
    const int* c = ec + std::size_t(H) * i;
    const float* v = ev + std::size_t(H) * i;
    double s = L.b[i];
    s -= double(v[0]) * x[c[0]];
    s -= double(v[1]) * x[c[1]];
    s -= double(v[2]) * x[c[2]];
    s -= double(v[3]) * x[c[3]];
    for (int p = L.optr[i]; p < L.optr[i + 1]; ++p) s -= double(L.oval[p]) * x[L.ocol[p]];
    x[i] = s * L.inv_diag[i];
  }
}

// Row i of A x on a coarse level.
inline double row_product(const Level& L, const double* x, int i) {
  constexpr int H = Level::kHead;
  static_assert(H == 4, "the loops below are written out for four");
  const int* c = L.ecol.data() + std::size_t(H) * i;
  const float* v = L.evals.data() + std::size_t(H) * i;
  double s = L.dval[i] * x[i];
  s += double(v[0]) * x[c[0]];
  s += double(v[1]) * x[c[1]];
  s += double(v[2]) * x[c[2]];
  s += double(v[3]) * x[c[3]];
  for (int p = L.optr[i]; p < L.optr[i + 1]; ++p) s += double(L.oval[p]) * x[L.ocol[p]];
  return s;
}

void spmv(const Level& L, const Buf<double>& x, Buf<double>& y) {
  for (int i = 0; i < L.n; ++i) y[i] = row_product(L, x.data(), i);
}

// The finest level as the cycle sees it: Newton's Jacobian has a unit
// diagonal and at most four off-diagonal entries a row, so a row is its four
// neighbour unknowns (the row itself, with weight 0, where there is none) and
// the entries in float. Why not the CSR level: half the bytes a row and no
// indirection, on the level that is half of every cycle's work. The Krylov
// product (apply_a) uses the same float weights in double arithmetic: the
// operator it solves with is J rounded to float (relative 6e-8 per entry),
// which moves a linear round's solution by a log-space residual of ~6e-8
// times |phi - 1| (itself ~ the switch residual 1e-2), far below the 1e-6
// that the exact evaluate() then checks; Newton's steps only need a good
// direction. Why not a double copy: 6.3 MB of fresh pages on a 512x512 map
// and 32 B more written a row by every evaluate (measured, --threads 1,
// alternated: cold solve 420/422/437 -> 401/396/420 ms CPU on rooms/8room_000,
// 448/453/435 -> 423/419/422 on random512-10-0; maze512-1-0 7 -> 8 BiCGStab its,
// CPU the same; the largest relative difference to the direct solve the same
// to three digits on the five default maps, e.g. 2.795e-9 -> 2.794e-9 on rooms).
struct FineRow {
  int nb[4];
  float w[4];
};

// Level 0's pattern as coarsen() reads it: five entries a row, the
// diagonal (position 5k) then the four neighbours of fine[k] (5k + 1 + q),
// the row itself where there is none (weight 0; its Galerkin image is the
// aggregate's diagonal, which a row's own diagonal puts first, so the coarse
// pattern and sums are those of the compact rows). Why five always: the
// Galerkin product's loop then has no branch per entry; and implicit,
// because a CSR copy of `fine`'s columns was 4.7 MB of fresh pages a
// 512x512 map.
struct FineRows {
  const Buf<FineRow>& fine;
  int nnz() const { return 5 * int(fine.size()); }
  template <class Fn>
  void row(int k, Fn fn) const {
    fn(5 * k, k);
    for (int q = 0; q < 4; ++q) fn(5 * k + 1 + q, fine[k].nb[q]);
  }
};

void gauss_seidel_fine(const Buf<FineRow>& A, const Buf<double>& b, Buf<double>& x, bool forward) {
  const int n = int(A.size());
  for (int k = 0; k < n; ++k) {
    const int i = forward ? k : n - 1 - k;
    const FineRow& a = A[i];
    x[i] = b[i] - (a.w[0] * x[a.nb[0]] + a.w[1] * x[a.nb[1]]) - (a.w[2] * x[a.nb[2]] + a.w[3] * x[a.nb[3]]);
  }
}

// The solver state kept with a potential for warm re-solves. In this
// file's anonymous namespace, so that its members are local to the library:
// with default visibility every call of a member that is not inlined went
// through the PLT (evaluate_row, 206k calls a pass on a 512x512 map).
struct MultigridCache : SolverCache {
  int width = 0, height = 0;
  std::size_t goal = 0;
  Buf<int> cell_of;       // unknown -> cell
  Buf<int> index;         // cell -> unknown or -1
  Buf<std::uint8_t> active;         // unknown still free and connected
  std::vector<Level> levels;
  Buf<FineRow> fine;  // level 0 for the cycle (see FineRow), written by evaluate
  Eigen::MatrixXd coarse_dense;  // the coarsest level, kept so that a re-solve allocates nothing
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_lu;
  Buf<double> F, delta;
  // The right-hand side of the current linear solve lives in F's storage (F
  // is dead from the moment the right-hand side is formed from it until the
  // next evaluate), and the linear form's diagonal shift exp(-F) - 1 is -rhs,
  // so neither needs a vector of its own (fresh pages, see below).
  Buf<double>& rhs = F;
  Buf<double> mant;  // per cell: psi = mant 2^-expo (see evaluate)
  Buf<int> expo;
  Buf<double> log_den;  // per row, 0: F[k] is final, else F[k] = ln(F[k] / log_den[k]) is still to be taken (see evaluate)
  bool linear_mode = false;  // apply_a adds the diagonal shift -rhs (the linear form) to J
  bool converged = false;  // did the last solve_step reach its tolerance
  int threads = 1;
  // BiCGStab's vectors, allocated once per map: fresh large allocations are
  // fresh pages, and page faults cost more than the arithmetic on this kind
  // of machine (~3 ns a byte). So every vector that can share storage does:
  // BiCGStab's shadow residual is rhs (r0 = rhs from delta = 0), its two
  // preconditioned vectors are never live together (ph_ holds both), its
  // s = r - alpha v is formed in r's storage (r is dead until r = s - omega t), level
  // 0's x and b are the caller's vectors swapped in (precondition), and
  // Newton's undo copy lives in v_ (dead between two linear solves).
  Buf<double> r_, p_, v_, ph_, t_;
  // Set-up scratch, and the initial guess's work arrays (solve_multigrid).
  SetupScratch setup;
  Buf<int> order;  // also the re-solve's work list (resolve_near_field_first)
  std::vector<int> bucket_head, bucket_next, bucket_item;  // grown, or reserved generously (see solve_multigrid_into)
  // resolve_multigrid's reachability search (reach is the guess's valued flags too).
  Buf<std::uint8_t> reach;
  std::vector<int> stack;

  void build(const FreeMask& mask, std::size_t goal_cell, const Buf<int>& order) {
    const double ta = thread_cpu_ms();
    width = mask.width;
    height = mask.height;
    goal = goal_cell;
    index.assign(std::size_t(width) * height, -1);
    cell_of.clear();
    cell_of.reserve(order.size());
    for (int c : order)
      if (std::size_t(c) != goal) {
        index[c] = int(cell_of.size());
        cell_of.push_back(c);
      }
    const int n = int(cell_of.size());
    if (levels.empty()) levels.emplace_back();
    Level& L = levels[0];
    L.n = n;
    // Level 0 keeps no CSR: its pattern is `fine` (FineRows). coarsen()
    // and the Galerkin product see it as five entries a row, 5k + q (see
    // FineRows).
    L.ptr.clear();
    L.col.clear();
    L.diag.clear();
    L.bx.resize(n);
    L.by.resize(n);
    fine.resize(n);
    for (int k = 0; k < n; ++k) {
      const int c = cell_of[k], ix = c % width, iy = c / width;
      L.bx[k] = ix;
      L.by[k] = iy;
      const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (int q = 0; q < 4; ++q) {
        const int jx = ix + d[q][0], jy = iy + d[q][1];
        fine[k].nb[q] = k;  // none: the row itself with weight 0
        fine[k].w[q] = 0.0f;
        if (mask.in_bounds(jx, jy) && index[jy * width + jx] >= 0) fine[k].nb[q] = index[jy * width + jx];
      }
    }
    L.val.clear();  // level 0's values live in fine
    active.assign(n, 1);
    const double tb = thread_cpu_ms();
    // Coarsen until a dense LU is cheap (every unknown is connected to the
    // goal, so growing blocks always end in a few nodes).
    constexpr int kCoarsest = 120;
    // A K-cycle visits level l up to 2^l times, so a level that shrinks by
    // only 2 (one-wide maze corridors: a 2x2 block holds one L-shaped piece)
    // costs as much as the one above it, and the cycle is O(n log n). Such a
    // level is aggregated from 4x4 blocks instead. Measured on maze512-1-0
    // (--threads 1): BiCGStab its 3 -> 7 but full solve 223 -> 160 ms CPU,
    // re-solve 121 -> 48 ms; rooms, random512, brc100d, Berlin (ratio >= 3.1
    // everywhere) unchanged. 4x4 blocks on every level instead: rooms 6 -> 15
    // Newton steps, random 12 -> 56 BiCGStab its.
    constexpr double kMinCoarsening = 2.5;
    std::size_t count = 1;
    for (; levels[count - 1].n > kCoarsest && count < 40; ++count) {
      if (levels.size() <= count) levels.emplace_back();
      auto coarsen_from = [&](int shift) {
        if (count == 1) coarsen(levels[0], levels[1], setup, shift, FineRows{fine});
        else coarsen(levels[count - 1], levels[count], setup, shift, CsrRows{levels[count - 1]});
      };
      coarsen_from(1);
      if (double(levels[count - 1].n) / levels[count].n < kMinCoarsening) coarsen_from(2);
    }
    levels.resize(count);
    for (std::size_t l = 1; l < levels.size(); ++l) {
      Level& lv = levels[l];
      lv.optr.assign(lv.n + 1, 0);
      lv.ocol.clear();
      lv.ecol.resize(std::size_t(Level::kHead) * lv.n);
      for (int i = 0; i < lv.n; ++i) {
        int q = 0;
        for (int p = lv.ptr[i]; p < lv.ptr[i + 1]; ++p)
          if (p != lv.diag[i]) {
            if (q < Level::kHead) lv.ecol[std::size_t(Level::kHead) * i + q++] = lv.col[p];
            else lv.ocol.push_back(lv.col[p]);
          }
        for (; q < Level::kHead; ++q) lv.ecol[std::size_t(Level::kHead) * i + q] = i;  // weight 0
        lv.optr[i + 1] = int(lv.ocol.size());
      }
      lv.evals.assign(lv.ecol.size(), 0.0f);
      lv.oval.assign(lv.ocol.size(), 0.0f);
      lv.dval.assign(lv.n, 0.0);
    }
    const double tc = thread_cpu_ms();
    // The K-cycle's vectors are needed on the coarse levels only (fresh
    // memory is page faults: ~10 us a page on this machine).
    for (std::size_t l = 0; l < levels.size(); ++l) {
      Level& lv = levels[l];
      if (l > 0) lv.x.assign(lv.n, 0.0), lv.b.assign(lv.n, 0.0), lv.y.assign(lv.n, 0.0), lv.w1.assign(lv.n, 0.0), lv.v2.assign(lv.n, 0.0), lv.w2.assign(lv.n, 0.0), lv.b0.assign(lv.n, 0.0);
    }
    F.assign(n, 0.0);
    delta.assign(n, 0.0);
    for (auto* v : {&r_, &p_, &v_, &ph_, &t_}) v->assign(n, 0.0);
    stack.reserve(std::size_t(n) + 1);
    if (trace_enabled()) {
      std::fprintf(stderr, "multigrid: set-up CPU ms: level 0 %.1f, coarse levels %.1f, vectors %.1f; rows (nnz):", tb - ta,
                   tc - tb, thread_cpu_ms() - tc);
      for (std::size_t l = 0; l < levels.size(); ++l)
        std::fprintf(stderr, " %d (%zu)", levels[l].n, l == 0 ? 5 * std::size_t(n) : levels[l].col.size());
      std::fprintf(stderr, "\n");
    }
  }

  // F and the Jacobian's fine-level values at U; returns max |F| over active unknowns.
  //
  // Why psi is split into mantissa and binary exponent: a row needs the four
  // ratios psi_n / psi_x = exp(U_x - U_n). Four exp calls per row were the
  // largest single cost of a Newton step; with psi_c = mant_c 2^-expo_c
  // (one exp per cell) a ratio is mant_n / mant_x times a power of two from a
  // table, whatever the size of U (a maze's 10^6 nats). Rows whose exponents
  // differ by more than the table (only far from the solution: there
  // neighbours differ by at most ln 4) take the exact path.
  //
  // Three passes, so that the exp and the log vectorise (simd_exp_log.hpp):
  // the split per cell, the rows (branches, no transcendental: F[k] holds
  // the log's argument), the log per row.
  double evaluate(const std::vector<double>& u) {
    Level& L = levels[0];
    const int ncell = width * height;
    mant.resize(ncell);
    expo.resize(ncell);
    log_den.resize(L.n);
    double worst = 0;
    // The passes are elementwise (a cell's bits do not depend on which thread
    // or which vector lane computes it); blocks only share them out.
    constexpr int kBlock = 4096;
    const int n = L.n;
#pragma omp parallel num_threads(threads) if (L.n > kParallelRows)
    {
#pragma omp for schedule(static)
      for (int b = 0; b < ncell; b += kBlock)
        simd_math::split_exp_neg(u.data() + b, std::min(kBlock, ncell - b), mant.data() + b, expo.data() + b, kFarExpo);
#pragma omp for schedule(static)
      for (int k = 0; k < n; ++k) {
        if (k + kPrefetchRows < n) {
          const int c = cell_of[k + kPrefetchRows];
          for (int cc : {c - width, c, c + width})
            if (cc >= 0 && cc < ncell) __builtin_prefetch(&mant[cc]), __builtin_prefetch(&expo[cc]);
        }
        evaluate_row(u, k);
      }
#pragma omp for schedule(static) reduction(max : worst)
      for (int b = 0; b < n; b += kBlock)
        worst = std::max(worst, simd_math::log_ratio_where(F.data() + b, log_den.data() + b, std::min(kBlock, n - b)));
    }
    return worst;
  }

  // Row k's weights, and F[k] itself (exact path, log_den[k] = 0) or
  // F[k] = sum psi_n and log_den[k] = 4 psi_x (both times 2^expo_x), whose
  // ratio's log is F (the division too is left to the vectorised pass).
  void evaluate_row(const std::vector<double>& u, int k) {
    log_den[k] = 0.0;
    if (!active[k]) {
      for (int q = 0; q < 4; ++q) fine[k].w[q] = 0.0f;
      F[k] = 0;
      return;
    }
    const int x = cell_of[k];
    // Neighbour cells (+x, -x, +y, -y), -1 off the map.
    const int ix = levels[0].bx[k], iy = levels[0].by[k];
    const int nb_cell[4] = {ix + 1 < width ? x + 1 : -1, ix > 0 ? x - 1 : -1, iy + 1 < height ? x + width : -1,
                            iy > 0 ? x - width : -1};
    // The ratios without a branch per neighbour (the branches mispredicted
    // on most rows): an off-map neighbour reads the row's own cell with
    // weight 0, a +inf one has mant 0; the rare rows that need the exact path
    // are flagged. The terms are added in the same order as a loop skipping
    // the zero ones, so F and J are the same bits.
    const double* pw = pow2_table() + kPow2Span;
    const double mx = mant[x];
    const int ex = expo[x];
    double e[4], s = 0;
    bool exact = mx == 0.0;
    for (int q = 0; q < 4; ++q) {
      const bool on = nb_cell[q] >= 0;
      const int n = on ? nb_cell[q] : x;
      const double mn = mant[n];
      const int en = expo[n];
      const int d = ex - en;
      const bool inf = mn == 0.0 && en == 0;
      const bool out = d > kPow2Span || d < -kPow2Span;
      exact |= on && !inf && (mn == 0.0 || out);
      const int dc = std::clamp(d, -kPow2Span, kPow2Span);
      e[q] = on ? mn * pw[dc] : 0.0;
      s += e[q];
    }
    // s > 0 (a row has a finite neighbour) makes s / (4 mx) a normal number:
    // the terms are mant 2^d with mant in [0.707, 1.415] and |d| <= 60.
    if (exact || !(s > 0.0)) {
      double un[4];
      double mu = kInf;
      for (int q = 0; q < 4; ++q) {
        un[q] = nb_cell[q] >= 0 ? u[nb_cell[q]] : kInf;
        mu = std::min(mu, un[q]);
      }
      s = 0;
      for (int q = 0; q < 4; ++q) s += (e[q] = un[q] < kInf ? std::exp(mu - un[q]) : 0.0);
      F[k] = u[x] - (kLn4 + mu - std::log(s));
    } else {
      F[k] = s;
      log_den[k] = 4.0 * mx;
    }
    const double inv = 1.0 / s;
    for (int q = 0; q < 4; ++q) {
      fine[k].w[q] = fine[k].nb[q] != k ? float(-e[q] * inv) : 0.0f;
    }
  }

  static constexpr int kPrefetchRows = 16;
  static constexpr int kPow2Span = 60;
  static constexpr int kFarExpo = 1 << 30;  // marks a finite U beyond the split's range (see evaluate)
  static const double* pow2_table() {
    static const std::array<double, 2 * kPow2Span + 1> t = [] {
      std::array<double, 2 * kPow2Span + 1> a{};
      for (int d = -kPow2Span; d <= kPow2Span; ++d) a[d + kPow2Span] = std::ldexp(1.0, d);
      return a;
    }();
    return t.data();
  }

  void galerkin() {
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
      Level &f = levels[l], &c = levels[l + 1];
      std::fill(c.val.begin(), c.val.end(), 0.0);
      if (l == 0) {
        for (int i = 0; i < f.n; ++i) {
          if (!active[i]) continue;  // identity rows would fake a sink on the coarse level
          const int* m = &f.cmap[5 * std::size_t(i)];  // the diagonal, then fine[i]'s four (see build)
          c.val[m[0]] += 1.0;
          for (int q = 0; q < 4; ++q) c.val[m[1 + q]] += double(fine[i].w[q]);
        }
      } else {
        const int nnz = f.ptr[f.n];  // rows are contiguous: one loop, no row boundaries
        for (int p = 0; p < nnz; ++p) c.val[f.cmap[p]] += f.val[p];
      }
      for (int I = 0; I < c.n; ++I)
        if (c.val[c.diag[I]] == 0.0) c.val[c.diag[I]] = 1.0;  // an aggregate of blocked cells only
    }
    for (std::size_t l = 1; l < levels.size(); ++l) {
      Level& lv = levels[l];
      lv.inv_diag.resize(lv.n);
      for (int i = 0, o = 0; i < lv.n; ++i) {
        int q = 0;
        for (int p = lv.ptr[i]; p < lv.ptr[i + 1]; ++p)
          if (p == lv.diag[i]) lv.dval[i] = lv.val[p], lv.inv_diag[i] = 1.0 / lv.val[p];
          else if (q < Level::kHead) lv.evals[std::size_t(Level::kHead) * i + q++] = float(lv.val[p]);
          else lv.oval[o++] = float(lv.val[p]);
      }
    }
    const Level& cl = levels.back();
    Eigen::MatrixXd& A = coarse_dense;
    A.setZero(cl.n, cl.n);
    if (levels.size() == 1) {  // a map of at most kCoarsest unknowns: level 0 itself, from its rows
      for (int i = 0; i < cl.n; ++i) {
        A(i, i) = 1.0;  // J's unit diagonal; an inactive row is an identity row (its weights are 0)
        for (int q = 0; q < 4; ++q) A(i, fine[i].nb[q]) += double(fine[i].w[q]);
      }
    } else {
      for (int i = 0; i < cl.n; ++i)
        for (int p = cl.ptr[i]; p < cl.ptr[i + 1]; ++p) A(i, cl.col[p]) = cl.val[p];
    }
    coarse_lu.compute(A);
  }

  // x_l ~= A_l^{-1} b_l.
  void vcycle(std::size_t l) {
    Level& L = levels[l];
    if (l + 1 == levels.size()) {
      const Eigen::Map<const Eigen::VectorXd> b(L.b.data(), L.n);
      Eigen::Map<Eigen::VectorXd>(L.x.data(), L.n) = coarse_lu.solve(b);
      return;
    }
    std::fill(L.x.begin(), L.x.end(), 0.0);
    Level& C = levels[l + 1];
    std::fill(C.b.begin(), C.b.end(), 0.0);
    if (l == 0) {
      gauss_seidel_fine(fine, L.b, L.x, true);
      for (int i = 0; i < L.n; ++i) {  // restrict b - A x
        const FineRow& a = fine[i];
        C.b[L.agg[i]] += L.b[i] - L.x[i] - (a.w[0] * L.x[a.nb[0]] + a.w[1] * L.x[a.nb[1]]) -
                         (a.w[2] * L.x[a.nb[2]] + a.w[3] * L.x[a.nb[3]]);
      }
    } else {
      gauss_seidel(L, true);
      for (int i = 0; i < L.n; ++i) C.b[L.agg[i]] += L.b[i] - row_product(L, L.x.data(), i);  // restrict b - A x
    }
    if (l + 2 < levels.size()) kcycle(l + 1);
    else vcycle(l + 1);  // the coarsest level: an exact solve
    for (int i = 0; i < L.n; ++i) L.x[i] += C.x[L.agg[i]];
    if (l == 0) gauss_seidel_fine(fine, L.b, L.x, false);
    else gauss_seidel(L, false);
  }

  // K-cycle on level c (Notay and Vassilevski): two coarse cycles
  // accelerated by a minimal-residual (GCR) combination, on C.b into C.x;
  // the second only where the first reduced the residual by less than
  // kKcycleSecond (their t = 0.25).
  static constexpr double kKcycleSecond = 0.25;
  //
  // No copies: vcycle(c) reads C.b without writing it and overwrites all of
  // C.x, so v1 and v2 are swapped out of C.x, and r1 is built in C.b0 and
  // swapped in (and back: the cycle leaves C.b as it found it).
  void kcycle(std::size_t c) {
    Level& C = levels[c];
    vcycle(c);
    std::swap(C.y, C.x);  // v1
    spmv(C, C.y, C.w1);   // w1 = A v1
    const double w11 = dot(C.w1, C.w1);
    if (!(w11 > 0)) {
      std::swap(C.y, C.x);
      return;
    }
    const double w1b = dot(C.w1, C.b), a1 = w1b / w11;
    // Notay's test: the second cycle only if the first left more than
    // kKcycleSecond of the residual (|r1|^2 = |b0|^2 - a1 (w1 . b0)).
    const double bb = dot(C.b, C.b);
    if (bb - a1 * w1b <= kKcycleSecond * kKcycleSecond * bb) {
      for (int i = 0; i < C.n; ++i) C.x[i] = a1 * C.y[i];
      return;
    }
    for (int i = 0; i < C.n; ++i) C.b0[i] = C.b[i] - a1 * C.w1[i];  // r1
    std::swap(C.b, C.b0);
    vcycle(c);
    std::swap(C.v2, C.x);
    spmv(C, C.v2, C.w2);
    const double beta = dot(C.w2, C.w1) / w11;
    for (int i = 0; i < C.n; ++i) C.w2[i] -= beta * C.w1[i], C.v2[i] -= beta * C.y[i];
    const double w22 = dot(C.w2, C.w2);
    const double a2 = w22 > 0 ? dot(C.w2, C.b) / w22 : 0.0;
    for (int i = 0; i < C.n; ++i) C.x[i] = a1 * C.y[i] + a2 * C.v2[i];
    std::swap(C.b, C.b0);
  }

  // out = M^-1 in. The vectors are swapped in and out of level 0, not copied
  // (vcycle(0) reads b without writing it and overwrites all of x).
  void precondition(Buf<double>& in, Buf<double>& out) {
    std::swap(levels[0].b, in);
    std::swap(levels[0].x, out);
    vcycle(0);
    std::swap(levels[0].x, out);
    std::swap(levels[0].b, in);
  }

  // The linear form of the equation at the current U0 (after evaluate(U0)):
  // with phi = exp(U0 - U), psi_x = mean of its neighbours' psi is exactly
  //     exp(-F_x) phi_x - sum_n Pi_xn phi_n = Pi_x,goal        (phi_goal = 1)
  // (row x of 4 psi_x = sum psi_n divided by sum_n exp(-U0_n)): Newton's
  // Jacobian with exp(-F) on the diagonal. Its entries are in [0, 1] off the
  // diagonal whatever U0 is; its solution is O(1) where U0 is good to O(1).
  // Unknown x = phi - 1, so the right-hand side is 1 - exp(-F), ~F near the
  // solution. Blocked rows stay identity rows with right-hand side 0.
  //
  // The hierarchy stays built from Newton's Jacobian J = I - Pi (the same
  // matrix with 1 on the diagonal): its rows sum to zero, so constants are its
  // near-null vectors and every Galerkin level is an M-matrix. The linear
  // form's own diagonal would break that on coarse aggregates wherever the
  // guess is off (row sums exp(-F) - 1 of either sign), so it enters only the
  // outer Krylov product, as A = J + diag(exp(-F) - 1).
  void linearise() {
    for (int k = 0; k < levels[0].n; ++k) rhs[k] = active[k] ? -std::expm1(-F[k]) : -0.0;  // in F's place
  }
  void apply_a(const Buf<double>& x, Buf<double>& y) const {
    const int n = levels[0].n;
    for (int k = 0; k < n; ++k) {
      const int* nb = fine[k].nb;
      const float* w = fine[k].w;
      y[k] = x[k] + (double(w[0]) * x[nb[0]] + double(w[1]) * x[nb[1]]) + (double(w[2]) * x[nb[2]] + double(w[3]) * x[nb[3]]);
    }
    if (linear_mode)
      for (int k = 0; k < n; ++k) y[k] += -rhs[k] * x[k];  // the shift exp(-F) - 1
  }

  // BiCGStab, right preconditioned, for A delta = rhs from delta = 0, until
  // done(residual, delta) or max_it iterations.
  template <class Done>
  int solve_step(Done done, int max_it) {
    const int n = levels[0].n;
    // s = r - alpha v overwrites r (r is not read again before r = s - omega t).
    auto &r = r_, &p = p_, &v = v_, &ph = ph_, &s = r_, &sh = ph_, &t = t_;
    const Buf<double>& rhat = rhs;
    for (int i = 0; i < n; ++i) r[i] = rhs[i], p[i] = v[i] = delta[i] = 0.0;
    converged = true;
    if (done(r, delta)) return 0;
    converged = false;
    double rho = 1, alpha = 1, omega = 1;
    int it = 0;
    while (it < max_it) {
      ++it;
      const double rho1 = dot(rhat, r);
      if (rho1 == 0) break;
      const double beta = (rho1 / rho) * (alpha / omega);
      rho = rho1;
      for (int i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
      precondition(p, ph);
      apply_a(ph, v);
      alpha = rho / dot(rhat, v);
      for (int i = 0; i < n; ++i) s[i] = r[i] - alpha * v[i], delta[i] += alpha * ph[i];
      if (done(s, delta)) {
        converged = true;
        break;
      }
      precondition(s, sh);
      apply_a(sh, t);
      const double tt = dot(t, t);
      omega = tt > 0 ? dot(t, s) / tt : 0.0;
      for (int i = 0; i < n; ++i) {
        delta[i] += omega * sh[i];
        r[i] = s[i] - omega * t[i];
      }
      if (done(r, delta)) {
        converged = true;
        break;
      }
      if (omega == 0 || !std::isfinite(omega)) break;
    }
    return it;
  }

  // Newton's step J delta = -F to relative residual `rel` (2-norm).
  int newton_step(double rel, int max_it) {
    linear_mode = false;
    for (int i = 0; i < levels[0].n; ++i) rhs[i] = -F[i];  // in place
    const double bnorm = std::sqrt(dot(rhs, rhs));
    return solve_step([&](const Buf<double>& r, const Buf<double>&) { return std::sqrt(dot(r, r)) <= rel * bnorm; },
                      max_it);
  }

  // The linear form's solve until every active row's residual relative to
  // its own term, |r_x| / (exp(-F_x) phi_x), is below `tol`: to first order
  // the log-space residual of U = U0 - ln phi (which is checked exactly after).
  int linear_step(double tol, int max_it) {
    const Level& L = levels[0];
    linear_mode = true;
    return solve_step(
        [&](const Buf<double>& r, const Buf<double>& x) {
          for (int k = 0; k < L.n; ++k) {
            const double phi = 1.0 + x[k];
            if (!(std::abs(r[k]) <= tol * (1.0 - rhs[k]) * phi)) return false;  // exp(-F) phi; also phi <= 0, NaN
          }
          return true;
        },
        max_it);
  }
};

// Caches of finished potentials, kept for the next solve: a 512x512 map's
// hierarchy and work vectors are ~60 MB, and on this kind of machine (a VM)
// first-touching fresh pages costs 10-15 us each, ~100-200 ms a solve (more
// than its Galerkin products). A potential's cache comes back here when the
// last copy of the potential is gone; its vectors keep their capacity, so the
// next solve on a map of that size touches no new pages. At most two are
// kept (a potential and its re-solve's full-solve check in the benchmarks).
struct CachePool {
  std::mutex mutex;
  std::vector<std::unique_ptr<MultigridCache>> idle;
};
CachePool& cache_pool() {
  static CachePool* pool = new CachePool;  // never destroyed: potentials may outlive static destruction
  return *pool;
}

std::shared_ptr<MultigridCache> take_cache() {
  CachePool& pool = cache_pool();
  MultigridCache* c = nullptr;
  {
    std::lock_guard<std::mutex> lock(pool.mutex);
    if (!pool.idle.empty()) {
      c = pool.idle.back().release();
      pool.idle.pop_back();
    }
  }
  if (!c) c = new MultigridCache;
  return std::shared_ptr<MultigridCache>(c, [](MultigridCache* p) {
    CachePool& pl = cache_pool();
    std::lock_guard<std::mutex> lock(pl.mutex);
    if (pl.idle.size() < 2) pl.idle.emplace_back(p);
    else delete p;
  });
}

// Adds the wall time of its scope to `ms` (SolveStats' phase times).
class PhaseTimer {
 public:
  explicit PhaseTimer(double& ms) : ms_(ms), t0_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() { ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& ms_;
  std::chrono::steady_clock::time_point t0_;
};

// Newton iterations from pot.u until max |F| <= tol.
void newton(MultigridCache& mg, const PlanningOptions& opts, LogPotential& pot, SolveStats& st) {
  const PhaseTimer timer(st.newton_ms);
  long linear = 0;
  int steps = 0;
  double res = mg.evaluate(pot.u);
  Buf<double>& saved = mg.v_;  // dead between two linear solves
  // After a rejected step every later step is solved to the full linear
  // tolerance. Why not only the next one (as until session 8): on three of
  // 620 MovingAI problems (cities/Denver_0_256 scenarios 935 and 936,
  // rooms/32room_007 scenario 1967) the loose steps after an accurate one
  // threw the residual up again (to 8e3), Newton cycled and gave up after 60
  // steps. Accurate Newton steps converge monotonically from above on this
  // convex equation with an M-matrix Jacobian (see the header), and they did:
  // 8, 8 and 11 steps (residual 2.3e-7, 1.6e-7, 5.0e-7). No step is rejected
  // on the maps the benchmarks time, so their figures are unchanged.
  bool accurate = false;
  // A Newton iteration that has not improved on its best residual for
  // kStallSteps accepted steps is cycling or diverging: it gives up then
  // rather than after newton_max_steps, so that the caller's fallback (the
  // direct solve) starts seconds earlier. Measured on every MovingAI map (620
  // problems, bench-planners --maps-per-set 0 --per-map 5): 6 stall, all at
  // their initial residual 0.80-0.85 (no step ever improved on the guess);
  // 3 of them had reached the tolerance after 60 steps (failed) and 3 after
  // 15-17 chaotic ones (cities/Denver_0_256's problem 2: residual 0.84, 23,
  // 61, ... 3.2, 0.39, 0.036), so the fallback costs those a direct solve.
  constexpr int kStallSteps = 10;
  double best = res;
  int since_best = 0;
  while (res > opts.residual_tol) {
    if (since_best >= kStallSteps)
      throw RuntimeError("planning: multigrid Newton stalled: no step below residual " + std::to_string(best) +
                         " in the last " + std::to_string(kStallSteps) + " (" + std::to_string(steps) + " steps)");
    if (steps >= opts.newton_max_steps || !std::isfinite(res))
      throw RuntimeError("planning: multigrid Newton did not reach residual " + std::to_string(opts.residual_tol) +
                         " in " + std::to_string(steps) + " steps (at " + std::to_string(res) + ")");
    const double tg0 = thread_cpu_ms();
    mg.galerkin();
    const double tg1 = thread_cpu_ms();
    // Inexact Newton: far from the solution the linearisation, not the
    // linear solve, limits the step, so the linear tolerance follows the
    // residual (Eisenstat and Walker's idea, in its simplest form). A loose
    // solve can give a wild step; such a step is undone and redone
    // accurately, and so is every step after it (see `accurate`).
    const double rel = accurate ? opts.newton_linear_rel : std::clamp(0.5 * res, opts.newton_linear_rel, 0.5);
    const int its = mg.newton_step(rel, accurate ? 300 : std::max(1, opts.newton_linear_iterations));
    linear += its;
    if (trace_enabled()) std::fprintf(stderr, "multigrid: Newton step %d from residual %.3g, %d BiCGStab its (CPU ms: galerkin %.1f, BiCGStab %.1f)\n", steps, res, its, tg1 - tg0, thread_cpu_ms() - tg1);
    for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
      if (mg.active[k]) {
        double& u = pot.u[mg.cell_of[k]];
        saved[k] = u;
        u = std::max(0.0, u + mg.delta[k]);  // psi <= 1 (maximum principle)
      }
    ++steps;
    const double te0 = thread_cpu_ms();
    const double res_new = mg.evaluate(pot.u);
    if (trace_enabled()) std::fprintf(stderr, "multigrid: evaluate %.1f ms CPU (this thread)\n", thread_cpu_ms() - te0);
    if (!accurate && !(res_new <= 10 * res + 1)) {
      for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
        if (mg.active[k]) pot.u[mg.cell_of[k]] = saved[k];
      res = mg.evaluate(pot.u);
      accurate = true;
      continue;
    }
    res = res_new;
    if (res < best) best = res, since_best = 0;
    else ++since_best;
    if (trace_enabled() && since_best > 0) std::fprintf(stderr, "multigrid: %d steps without a new best\n", since_best);
  }
  st.residual = res;
  st.iterations += steps;
  st.linear_iterations += linear;
}

// The linear form (MultigridCache::linearise) solved at U0 = pot.u, then
// U = U0 - ln phi. The equation is linear in phi, so there is no Newton
// overshoot and the Galerkin products are formed once per round; but the
// stopping test is relative per cell (|r_x| <= tol phi_x), so U0 must be good
// to O(1) everywhere: where phi spans tens of orders of magnitude BiCGStab's
// 2-norm cannot resolve the small ones. That holds for the previous solution
// of a re-solve, and for Newton's iterate once its residual is small; the
// bucket-queue guess is 10-80 nats low on open maps, so it does not.
// Returns false (pot.u as it was) when a round does not converge in
// opts.linear_max_iterations, so that the caller can fall back to Newton.
bool linear_rounds(MultigridCache& mg, const PlanningOptions& opts, LogPotential& pot, SolveStats& st, double& res) {
  const PhaseTimer timer(st.linear_ms);
  constexpr int kMaxRounds = 3;  // one does it on every map measured; more means U0 was not good enough
  Buf<double>& saved = mg.v_;  // dead between two linear solves
  int rounds = 0;
  while (res > opts.residual_tol) {
    if (rounds >= kMaxRounds || !std::isfinite(res)) return false;
    mg.linearise();
    mg.galerkin();
    // Half the stated tolerance: the stopping test is first order in the
    // residual and BiCGStab's recursive residual drifts from the true one.
    const int its = mg.linear_step(0.5 * opts.residual_tol, opts.linear_max_iterations);
    st.linear_iterations += its;
    if (!mg.converged) {
      if (trace_enabled()) std::fprintf(stderr, "multigrid: linear round %d did not converge in %d its\n", rounds + 1, its);
      return false;
    }
    for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
      if (mg.active[k]) {
        double& u = pot.u[mg.cell_of[k]];
        saved[k] = u;
        u = std::max(0.0, u - std::log(1.0 + mg.delta[k]));  // phi > 0 (tested); psi <= 1
      }
    ++rounds;
    const double res_new = mg.evaluate(pot.u);
    if (trace_enabled())
      std::fprintf(stderr, "multigrid: linear round %d, %d BiCGStab its, residual %.3g\n", rounds, its, res_new);
    if (!(res_new < res)) {
      for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
        if (mg.active[k]) pot.u[mg.cell_of[k]] = saved[k];
      res = mg.evaluate(pot.u);
      return false;
    }
    ++st.linear_rounds;
    res = res_new;
  }
  return true;
}

// Newton until the residual is below opts.linear_switch_residual, then the
// linear form; Newton to the end if the linear form fails. A warm start
// tries resolve_near_field_first() before this: the previous solution is
// exact away from a new obstacle, but behind it U rises by nats, too far for
// the linear form's per-cell test (measured: straight to the linear form,
// random512-10-0's re-solve failed its 100 iterations and fell back to Newton).
void converge(MultigridCache& mg, const PlanningOptions& opts, LogPotential& pot, SolveStats& st) {
  st.iterations = 0;
  st.linear_iterations = 0;
  st.linear_rounds = 0;
  st.newton_ms = st.linear_ms = 0;
  if (opts.multigrid_method == MultigridMethod::Linear) {
    PlanningOptions until = opts;
    until.residual_tol = std::max(opts.residual_tol, opts.linear_switch_residual);
    newton(mg, until, pot, st);
    double res = st.residual;
    if (linear_rounds(mg, opts, pot, st, res)) {
      st.residual = res;
      return;
    }
  }
  newton(mg, opts, pot, st);
}

// The re-solve's fast path (see log_potential_near_field.cpp): the cells
// around the new obstacle relaxed until no residual exceeds
// opts.resolve_near_field_residual, then the linear form over the map, no
// Newton step. Measured (bench-potential, the five default maps): 1-4 Newton
// steps (each an evaluate, a Galerkin product and a BiCGStab iteration)
// saved, for between 3 fewer and 3 more iterations in the linear form.
// NotTried when it does not apply (pot.u then as relaxed so far: the
// relaxation only lowered residuals above its tolerance, as good a start for
// converge() as the previous U); Failed when the linear form did not
// converge in opts.resolve_linear_max_iterations.
enum class NearField { NotTried, Done, Failed };
NearField resolve_near_field_first(MultigridCache& mg, const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                                   const PlanningOptions& opts, LogPotential& pot, SolveStats& st) {
  if (opts.multigrid_method != MultigridMethod::Linear || !(opts.resolve_near_field_residual > 0)) return NearField::NotTried;
  // The work list lives in the initial guess's order (dead after build(),
  // one entry per cell of the goal's component at the cold solve, at least
  // one per cell the list can hold: the unknowns).
  if (mg.order.size() < st.unknowns) return NearField::NotTried;
  double res = 0;
  {
    const PhaseTimer timer(st.near_field_ms);
    const double t0 = thread_cpu_ms();
    // At most about two evaluates' worth of cell updates (a wall of new
    // cells is not a local change: Newton handles it).
    const RelaxStats rs = relax_above(mask, newly_blocked, opts.resolve_near_field_residual, 2.0 * double(st.unknowns),
                                      mg.reach.data(), mg.order.data(), mg.order.size(), pot);
    if (trace_enabled())
      std::fprintf(stderr, "multigrid: re-solve near field %ld updates%s (CPU ms %.1f)\n", rs.updates,
                   rs.exhausted ? ", budget exhausted" : "", thread_cpu_ms() - t0);
    if (rs.exhausted) return NearField::NotTried;
    res = mg.evaluate(pot.u);
  }
  if (trace_enabled()) std::fprintf(stderr, "multigrid: residual after the near field %.3g\n", res);
  PlanningOptions capped = opts;
  capped.linear_max_iterations = opts.resolve_linear_max_iterations;
  // A first round only to the cold solve's switch residual, re-linearised
  // from there to the end: the change is nats over a room behind a door
  // (phi ~ 0.1), and one round from there spent its iterations on it at the
  // per-cell test's full accuracy. Measured (BiCGStab its, one round -> two):
  // bench-potential rooms 12 -> 12, maze 3 -> 4, random512-10-0 11 -> 11,
  // brc100d 10 -> 7, Berlin 10 -> 11; bench-planners' re-plans on
  // random512-10-0 10, 10, 19, 15, 19 -> 8, 10, 11, 9, 10 (Newton first:
  // 10-11 and 4-5 more evaluates), on 16room_000 11, 8, 12, 10 -> 7, 8, 10, 9.
  PlanningOptions first = capped;
  first.residual_tol = std::max(opts.residual_tol, opts.linear_switch_residual);
  if (linear_rounds(mg, first, pot, st, res) && linear_rounds(mg, capped, pot, st, res)) {
    st.residual = res;
    return NearField::Done;
  }
  if (trace_enabled()) std::fprintf(stderr, "multigrid: re-solve near field first failed\n");
  return NearField::Failed;
}
}  // namespace

LogPotential solve_multigrid(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                             SolveStats* stats) {
  LogPotential pot;
  solve_multigrid_into(mask, goal, opts, pot, stats);
  return pot;
}

void solve_multigrid_into(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& pot,
                          SolveStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  // pot's own hierarchy and buffers, unless a copy of pot shares them (then
  // they stay that copy's and a pooled cache is taken).
  std::shared_ptr<MultigridCache> mg = std::dynamic_pointer_cast<MultigridCache>(pot.solver_cache);
  pot.solver_cache.reset();
  if (!mg || mg.use_count() > 1) mg = take_cache();
  reset_to_goal_only(mask, goal, pot);
  const int w = mask.width;
  const std::size_t gi = std::size_t(goal.y()) * w + goal.x();
  // Cells valued in order of increasing U (Dijkstra with lazy deletion): the
  // goal's component, and the initial guess. Valuing the smallest U first keeps
  // a cell's guess consistent with its lowest neighbours, whichever way the
  // front reached them (a breadth-first order meets itself with jumps of tens
  // in U where a fast corridor front and a slow room front collide).
  const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  // ln of the decay ratio for m unvalued and k valued free neighbours (see
  // the header), tabulated: the guess is the set-up's largest loop.
  double log_ratio[5][5] = {};
  for (int m = 0; m <= 4; ++m)
    for (int k = 1; k + m <= 4; ++k)
      log_ratio[m][k] = std::log(m == 0 ? k / 4.0 : (2.0 - std::sqrt(std::max(0.0, 4.0 - double(m * k)))) / m);
  // A cell's tentative value is kept in pot.u until it is valued (a flag per
  // cell in the re-solve's reach array, unused here: 1 byte a cell instead of
  // an 8-byte array of fresh pages).
  Buf<std::uint8_t>& valued = mg->reach;
  valued.assign(pot.u.size(), 0);
  auto guess = [&](int c) {
    const int ix = c % w, iy = c / w;
    double mu = kInf, un[4];
    int m = 0, k = 0;
    for (int q = 0; q < 4; ++q) {
      const int jx = ix + d[q][0], jy = iy + d[q][1];
      un[q] = kInf;
      if (!mask.is_free(jx, jy)) continue;
      const int j = jy * w + jx;
      if (valued[j]) un[q] = pot.u[j], mu = std::min(mu, un[q]), ++k;
      else ++m;
    }
    if (k == 1) return mu - log_ratio[m][k];  // most cells: one valued neighbour, no exp or log
    double s = 0;
    for (double v : un)
      if (v < kInf) s += v == mu ? 1.0 : std::exp(mu - v);
    const double ubar = mu - std::log(s / k);  // log-mean-exp of the valued neighbours
    return ubar - log_ratio[m][k];
  };
  Buf<int>& order = mg->order;
  order.clear();
  // A bucket queue (Dial's algorithm) instead of a binary heap: the order
  // only has to be increasing to within a bucket width for the guess to be
  // consistent, and it is several times cheaper. Keys below the current
  // bucket (a new valued neighbour can lower a guess) go into the current one.
  constexpr double kBucketWidth = 0.05;
  // bucket -> first entry; entry -> next entry, cell
  std::vector<int>&head = mg->bucket_head, &next = mg->bucket_next, &item = mg->bucket_item;
  head.clear(), next.clear(), item.clear();
  // A cell is pushed once per newly valued neighbour, at most four times;
  // reserving (untouched memory costs nothing) saves the regrowth copies.
  next.reserve(4 * pot.u.size()), item.reserve(4 * pot.u.size()), order.reserve(pot.u.size());
  auto push = [&](double t, int c, std::size_t cur) {
    const std::size_t b = std::max(cur, std::size_t(t / kBucketWidth));
    if (b >= head.size()) head.resize(b + 1 + head.size() / 2, -1);
    next.push_back(head[b]);
    item.push_back(c);
    head[b] = int(item.size()) - 1;
  };
  push(0.0, int(gi), 0);
  pot.u[gi] = 0;
  for (std::size_t cur = 0; cur < head.size(); ++cur) {
    while (head[cur] >= 0) {
      const int e = head[cur];
      head[cur] = next[e];
      const int c = item[e];
      if (valued[c]) continue;  // valued already (an older entry)
      valued[c] = 1;  // at its tentative value, in pot.u
      order.push_back(c);
      const int ix = c % w, iy = c / w;
      for (auto& q : d) {
        const int jx = ix + q[0], jy = iy + q[1];
        if (!mask.is_free(jx, jy)) continue;
        const int j = jy * w + jx;
        if (valued[j]) continue;
        pot.u[j] = guess(j);
        push(pot.u[j], j, cur);
      }
    }
  }
  const double t_guess = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  mg->threads = opts.threads > 0 ? opts.threads : omp_get_max_threads();
  mg->build(mask, gi, order);
  SolveStats st;
  st.guess_ms = t_guess;
  st.setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() - t_guess;
  if (trace_enabled())
    std::fprintf(stderr, "multigrid: guess %.1f ms, hierarchy %.1f ms, %zu levels\n", st.guess_ms, st.setup_ms,
                 mg->levels.size());
  st.solver = "multigrid";
  st.unknowns = mg->cell_of.size();
  converge(*mg, opts, pot, st);
  pot.solver_cache = mg;
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
}

SolveStats resolve_multigrid(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                             const PlanningOptions& opts, LogPotential& pot) {
  const auto t0 = std::chrono::steady_clock::now();
  const int w = mask.width;
  auto mg = std::dynamic_pointer_cast<MultigridCache>(pot.solver_cache);
  const std::size_t gi = std::size_t(pot.goal.y()) * w + pot.goal.x();
  SolveStats st;
  if (!mg || mg->width != mask.width || mg->height != mask.height || mg->goal != gi) {
    mg.reset();
    solve_multigrid_into(mask, pot.goal, opts, pot, &st);
    st.fell_back = true;
    st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return st;
  }
  st.solver = "multigrid_warm";
  for (const auto& c : newly_blocked)
    if (mask.in_bounds(c.x(), c.y())) pot.u[std::size_t(c.y()) * w + c.x()] = kInf;
  // Reachability changes only if the new cells cut the map; a breadth-first
  // search over the still-active unknowns finds the cut-off ones.
  Buf<std::uint8_t>& reach = mg->reach;
  std::vector<int>& stack = mg->stack;
  reach.assign(pot.u.size(), 0);
  stack.assign(1, int(gi));
  reach[gi] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int ix = c % w, iy = c / w;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& q : d) {
      const int jx = ix + q[0], jy = iy + q[1];
      if (!mask.is_free(jx, jy)) continue;
      const int j = jy * w + jx;
      if (!reach[j]) reach[j] = 1, stack.push_back(j);
    }
  }
  std::size_t unknowns = 0;
  for (std::size_t k = 0; k < mg->cell_of.size(); ++k) {
    const int c = mg->cell_of[k];
    mg->active[k] = reach[c] && mask.free[c];
    if (!mg->active[k]) pot.u[c] = kInf;
    unknowns += mg->active[k];
  }
  st.unknowns = unknowns;
  mg->threads = opts.threads > 0 ? opts.threads : omp_get_max_threads();
  st.iterations = st.linear_iterations = st.linear_rounds = 0;
  const NearField nf = resolve_near_field_first(*mg, mask, newly_blocked, opts, pot, st);
  if (nf == NearField::NotTried) converge(*mg, opts, pot, st);
  if (nf == NearField::Failed) {
    // Why a full solve and not Newton from here: measured on
    // rooms/16room_000 (bench-planners, problem 2), the linear form failed
    // its 100 iterations, and Newton from the previous U (the path before
    // the near field, too) stalled after 300-iteration steps and fell back
    // to the direct solve, 4.7 s; the full solve from its initial guess
    // converges (0.55 s with the failed 30 iterations). Not the kept
    // hierarchy: rebuilt for the new map (20 ms), the linear form failed the
    // same way, and on the five bench-potential maps it saved no iteration.
    // How often: 1 of 25 re-plans in bench-planners --maps-per-set 1, 2 of
    // 51 in return_obstacle's missions (seeds 1-6; there the second round's
    // BiCGStab stalled near |r| 1e-4 and then diverged, 17 ms instead of 4:
    // keeping a failed round's best iterate is left to try).
    const long wasted = st.linear_iterations;
    mg.reset();  // pot's cache is then used by none but pot: the full solve reuses its buffers
    solve_multigrid_into(mask, pot.goal, opts, pot, &st);
    st.linear_iterations += wasted;
    st.fell_back = true;
    st.fallback_reason = "re-solve: the linear form after the near field did not converge in " +
                         std::to_string(opts.resolve_linear_max_iterations) + " BiCGStab iterations; full solve";
  }
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace tagalong::planning
