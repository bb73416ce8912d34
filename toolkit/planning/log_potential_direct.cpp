// Direct solve of the 5-point Laplace equation (a baseline since the
// multigrid solver; see the limit at the end of this comment).
//
// How the range problem is avoided: the matrix A (4 on the diagonal, -1 per
// free 4-neighbour, over the free cells connected to the goal) is a symmetric
// M-matrix with entries of order 1, so its LDL^T factorisation (Eigen's
// SimplicialLDLT, AMD ordering) is well scaled and is done in plain double.
// Only the solution psi spans thousands of orders of magnitude. For an
// M-matrix, L has no positive off-diagonal entries and D is positive, so both
// triangular solves add non-negative terms only: they are subtraction-free,
// hence accurate to a few ulps relative in every entry however small. We run
// them in an extended-exponent number (a double mantissa and an integer power
// of two), which never underflows, and convert to U = -ln psi at the end.
//
// Limit (found in session 2 on MovingAI's maze512-1-0): the factor L itself
// is computed in plain double, and its fill entries along a long corridor are
// products of ~0.27 per cell, so they underflow to 0 after ~550 cells of
// elimination. Cells beyond that come out as +inf (no path) or inaccurate;
// max_residual() shows it (inf), and solve_potential() refuses such a field.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>

#include "core/error.hpp"
#include "planning/log_potential.hpp"

namespace tagalong::planning {

namespace {

// x = m * 2^e with m in [0.5, 1), or m = 0 for zero.
struct ExtNum {
  double m = 0;
  long e = 0;
};

// 2^-k for k in [0, 1100]; beyond that a term is below a double's precision.
const std::array<double, 1101>& neg_pow2() {
  static const std::array<double, 1101> t = [] {
    std::array<double, 1101> a{};
    for (int k = 0; k <= 1100; ++k) a[k] = std::ldexp(1.0, -k);
    return a;
  }();
  return t;
}

ExtNum normalise(double s, long e) {
  if (s == 0) return {0, 0};
  int k = 0;
  const double m = std::frexp(s, &k);
  return {m, e + k};
}

// sum_k c_k * x_k + rhs, all c_k >= 0 and x_k >= 0, in extended exponent.
// `terms` yields (coefficient, ExtNum) pairs twice: once for the largest
// exponent, once to add up scaled mantissas.
template <typename ForEach>
ExtNum positive_sum(const ExtNum& rhs, ForEach&& for_each) {
  const auto& p2 = neg_pow2();
  long emax = rhs.m != 0 ? rhs.e : LONG_MIN;
  for_each([&](double, const ExtNum& x) {
    if (x.m != 0) emax = std::max(emax, x.e);
  });
  if (emax == LONG_MIN) return {0, 0};
  auto scaled = [&](double m, long e) {
    const long d = emax - e;
    return d > 1100 ? 0.0 : m * p2[d];
  };
  double s = rhs.m != 0 ? scaled(rhs.m, rhs.e) : 0.0;
  for_each([&](double c, const ExtNum& x) {
    if (x.m != 0 && c > 0) s += c * scaled(x.m, x.e);
  });
  return normalise(s, emax);
}

}  // namespace

LogPotential solve_direct(const FreeMask& mask, Eigen::Vector2i goal, SolveStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  LogPotential pot = goal_only_potential(mask, goal);
  const int w = mask.width, h = mask.height;
  const std::size_t gi = std::size_t(goal.y()) * w + goal.x();

  // Unknowns: the goal's 4-connected component without the goal itself.
  const std::vector<int> comp = components(mask);
  const int gc = comp[gi];
  std::vector<int> index(comp.size(), -1);
  std::vector<int> cell_of;
  for (std::size_t i = 0; i < comp.size(); ++i)
    if (comp[i] == gc && i != gi) {
      index[i] = int(cell_of.size());
      cell_of.push_back(int(i));
    }
  const int n = int(cell_of.size());
  if (n > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(std::size_t(n) * 3);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) {
      const int i = cell_of[k], ix = i % w, iy = i / w;
      trip.emplace_back(k, k, 4.0);
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (auto& d : nb) {
        const int jx = ix + d[0], jy = iy + d[1];
        if (!mask.in_bounds(jx, jy)) continue;
        const std::size_t j = std::size_t(jy) * w + jx;
        if (j == gi) b[k] += 1.0;
        else if (index[j] >= 0 && index[j] < k) trip.emplace_back(k, index[j], -1.0);
      }
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(A);
    if (ldlt.info() != Eigen::Success) throw RuntimeError("planning: LDL^T factorisation of the Laplacian failed");
    const Eigen::SparseMatrix<double>& L = ldlt.matrixL().nestedExpression();  // column-major, unit lower
    const Eigen::VectorXd& D = ldlt.vectorD();
    const auto& perm = ldlt.permutationP().indices();  // (P b)[perm[i]] = b[i]
    // Row access for the forward solve.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> Lr = L;

    std::vector<ExtNum> z(n);
    for (int i = 0; i < n; ++i) z[perm[i]] = normalise(b[i], 0);
    // L z = P b, rows in order: z_i = (Pb)_i + sum_{j<i} (-L_ij) z_j.
    for (int i = 0; i < n; ++i) {
      const ExtNum rhs = z[i];
      z[i] = positive_sum(rhs, [&](auto&& f) {
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Lr, i); it; ++it)
          if (it.col() < i) f(-it.value(), z[it.col()]);
      });
    }
    for (int i = 0; i < n; ++i) {
      if (!(D[i] > 0)) throw RuntimeError("planning: non-positive pivot in the Laplacian (numerical failure)");
      z[i] = z[i].m == 0 ? z[i] : normalise(z[i].m / D[i], z[i].e);
    }
    // L^T x = z, rows from the bottom: x_i = z_i + sum_{j>i} (-L_ji) x_j
    // (column i of the column-major L).
    for (int i = n - 1; i >= 0; --i) {
      const ExtNum rhs = z[i];
      z[i] = positive_sum(rhs, [&](auto&& f) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(L, i); it; ++it)
          if (it.row() > i) f(-it.value(), z[it.row()]);
      });
    }
    constexpr double kLn2 = 0.69314718055994531;
    for (int i = 0; i < n; ++i) {
      const ExtNum& x = z[perm[i]];
      pot.u[cell_of[i]] = x.m > 0 ? -(std::log(x.m) + double(x.e) * kLn2) : kInf;
    }
  }
  if (stats) {
    stats->solver = "direct";
    stats->iterations = 1;
    stats->unknowns = std::size_t(n);
    stats->fell_back = false;
    stats->time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    stats->residual = max_residual(mask, pot);
  }
  return pot;
}

}  // namespace tagalong::planning
