#include "tracking/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <Eigen/Eigenvalues>

#include "core/error.hpp"

namespace tagalong::tracking {

FusionAxis parse_fusion_axis(const std::string& s, const std::string& file, const std::string& field) {
  if (s == "agreement") return FusionAxis::kAgreement;
  if (s == "first") return FusionAxis::kFirst;
  throw InputError(file, field, "expected agreement or first, got '" + s + "'");
}

FusionScale parse_fusion_scale(const std::string& s, const std::string& file, const std::string& field) {
  if (s == "moments") return FusionScale::kMoments;
  if (s == "ranks") return FusionScale::kRanks;
  throw InputError(file, field, "expected moments or ranks, got '" + s + "'");
}

double inverse_normal_cdf(double p) {
  // Acklam's rational approximation (relative error < 1.2e-9 over (0, 1)):
  // neither the standard library nor Eigen or OpenCV has the normal quantile.
  if (!(p > 0 && p < 1)) return p <= 0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo || p > 1 - lo) {
    const double q = std::sqrt(-2 * std::log(p < lo ? p : 1 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    return p < lo ? x : -x;
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

Eigen::VectorXd normal_scores(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  std::vector<Eigen::Index> order(std::size_t(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) order[std::size_t(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return x(a) < x(b); });
  Eigen::VectorXd out(n);
  for (Eigen::Index k = 0; k < n;) {
    Eigen::Index e = k;  // ties share their average rank
    while (e + 1 < n && x(order[std::size_t(e + 1)]) == x(order[std::size_t(k)])) ++e;
    const double rank = 0.5 * double(k + e) + 1;  // 1-based
    const double z = inverse_normal_cdf((rank - 0.5) / double(n));
    for (Eigen::Index j = k; j <= e; ++j) out(order[std::size_t(j)]) = z;
    k = e + 1;
  }
  return out;
}

FusionStats parse_fusion_stats(const std::string& s, const std::string& file, const std::string& field) {
  if (s == "observed") return FusionStats::kObserved;
  if (s == "all") return FusionStats::kAll;
  throw InputError(file, field, "expected observed or all, got '" + s + "'");
}

FusionResult fuse(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::array<double, 3>>& raw,
                  const CueSet& cues, double d_a_m, FusionAxis axis, FusionStats stats, FusionScale scale,
                  const std::vector<std::array<bool, 3>>& no_evidence) {
  const std::size_t n = std::min(xy.size(), raw.size());
  FusionResult out;
  out.VL.assign(n, 0);
  out.VH.assign(n, 0);
  out.VC.assign(n, 0);
  out.V.assign(n, 0);
  if (n == 0) return out;
  std::vector<int> active;
  for (int c = 0; c < 3; ++c)
    if (cues.on[std::size_t(c)]) active.push_back(c);
  const int m = int(active.size());
  if (m == 0) return out;

  const bool any_ne = !no_evidence.empty();
  auto ne = [&](std::size_t i, int c) { return any_ne && no_evidence[i][std::size_t(c)]; };
  // Unavailable values take the frame's lowest available value of that cue
  // (values without evidence are left out below instead).
  Eigen::MatrixXd X(n, m);
  for (int a = 0; a < m; ++a) {
    const int c = active[std::size_t(a)];
    double lo = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(raw[i][std::size_t(c)])) lo = std::min(lo, raw[i][std::size_t(c)]);
    if (!std::isfinite(lo)) lo = 0;
    for (std::size_t i = 0; i < n; ++i)
      X(Eigen::Index(i), a) = ne(i, c) ? 0.0 : std::isfinite(raw[i][std::size_t(c)]) ? raw[i][std::size_t(c)] : lo;
  }
  // Eq. 10-12: averages over the a_i points within d_a; a cue's average
  // over the neighbours with evidence of it. A point none of whose
  // neighbours has evidence of a cue has none itself (`blank`).
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(Eigen::Index(n), m);
  std::vector<std::array<bool, 3>> blank(n, {false, false, false});
  const double d2 = d_a_m * d_a_m;
  for (std::size_t i = 0; i < n; ++i) {
    std::array<int, 3> a_i{0, 0, 0};
    for (std::size_t j = 0; j < n; ++j)
      if ((xy[i] - xy[j]).squaredNorm() <= d2)
        for (int a = 0; a < m; ++a)
          if (!ne(j, active[std::size_t(a)])) {
            S(Eigen::Index(i), a) += X(Eigen::Index(j), a);
            ++a_i[std::size_t(a)];
          }
    for (int a = 0; a < m; ++a) {
      if (a_i[std::size_t(a)] > 0) S(Eigen::Index(i), a) /= double(a_i[std::size_t(a)]);
      else blank[i][std::size_t(a)] = true;
    }
  }
  // kRanks: each cue's averaged values replaced by their normal scores, so
  // every cue enters Eq. 13-17 with the same (Gaussian) spread whatever the
  // shape of its own distribution; see FusionScale.
  // Points without evidence of the cue take no rank.
  if (scale == FusionScale::kRanks)
    for (int a = 0; a < m; ++a) {
      std::vector<Eigen::Index> seen;
      for (std::size_t i = 0; i < n; ++i)
        if (!blank[i][std::size_t(a)]) seen.push_back(Eigen::Index(i));
      if (seen.size() == n) S.col(a) = normal_scores(S.col(a));
      else if (!seen.empty()) S(seen, a) = normal_scores(Eigen::VectorXd(S(seen, a)));
    }
  // Which points the statistics of Eq. 13-16 are taken over. With
  // kObserved, only the points where every cue of the set was measured: a
  // point outside the camera has no H and no C, and the lowest-value
  // stand-ins it carries would, counted as evidence, make H and C look
  // strongly correlated (both "low" together wherever the camera does not
  // look) whatever they say inside the image, and so decide the weights of
  // Eq. 17. The stand-ins are then standardised with the observed points'
  // mean and deviation (they stay the lowest values). Fewer than two such
  // points: every point, as kAll.
  // Points without evidence of a cue (`blank`) do not enter the
  // statistics: that cue's mean and deviation leave them out, the
  // covariance leaves them out altogether (a point counts there only with
  // every cue), and their standardised value of the cue is 0, the frame's
  // mean: neither for nor against them.
  auto any_blank = [&](std::size_t i) {
    for (int a = 0; a < m; ++a)
      if (blank[i][std::size_t(a)]) return true;
    return false;
  };
  std::vector<Eigen::Index> rows;
  if (stats == FusionStats::kObserved)
    for (std::size_t i = 0; i < n; ++i) {
      bool all_seen = !any_blank(i);
      for (int c : active) all_seen = all_seen && std::isfinite(raw[i][std::size_t(c)]);
      if (all_seen) rows.push_back(Eigen::Index(i));
    }
  else
    for (std::size_t i = 0; i < n; ++i)
      if (!any_blank(i)) rows.push_back(Eigen::Index(i));
  if (rows.size() < 2) {
    rows.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (!any_blank(i)) rows.push_back(Eigen::Index(i));
    if (rows.size() < 2) {
      rows.resize(n);
      for (std::size_t i = 0; i < n; ++i) rows[i] = Eigen::Index(i);
    }
  }
  out.stat_points = rows.size();
  const bool every_point = rows.size() == n;  // no copies then (the default)
  Eigen::MatrixXd Sr;
  if (!every_point) Sr = S(rows, Eigen::all);
  const Eigen::MatrixXd& Ss = every_point ? S : Sr;
  // Eq. 13-15: standardise.
  Eigen::MatrixXd Z(Eigen::Index(n), m);
  for (int a = 0; a < m; ++a) {
    double mean = 0, sd = 0;
    if (stats == FusionStats::kAll && any_ne) {
      // Over every point with evidence of this cue.
      double s1 = 0, s2 = 0;
      int k = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (!blank[i][std::size_t(a)]) {
          s1 += S(Eigen::Index(i), a);
          ++k;
        }
      mean = k > 0 ? s1 / k : 0.0;
      for (std::size_t i = 0; i < n; ++i)
        if (!blank[i][std::size_t(a)]) s2 += (S(Eigen::Index(i), a) - mean) * (S(Eigen::Index(i), a) - mean);
      sd = k > 0 ? std::sqrt(s2 / k) : 0.0;
    } else {
      mean = Ss.col(a).mean();
      sd = std::sqrt((Ss.col(a).array() - mean).square().mean());
    }
    Z.col(a) = sd > 1e-12 * std::max(1.0, std::abs(mean)) ? Eigen::VectorXd((S.col(a).array() - mean) / sd)
                                                            : Eigen::VectorXd::Zero(Eigen::Index(n));
    for (std::size_t i = 0; i < n; ++i)
      if (blank[i][std::size_t(a)]) Z(Eigen::Index(i), a) = 0;
  }
  // Eq. 16: covariance of the standardised values (their means over the
  // statistics' points are 0).
  Eigen::MatrixXd Zr;
  if (!every_point) Zr = Z(rows, Eigen::all);
  const Eigen::MatrixXd& Zs = every_point ? Z : Zr;
  const Eigen::MatrixXd cov = (Zs.transpose() * Zs) / double(rows.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  // Which component: every cue is a person likelihood (higher = more
  // person-like), so the integrated value is read along the component that
  // carries the cues' agreement. The variance of the cue sum splits over the
  // components as 1' Sigma 1 = sum_k lambda_k (v_k . 1)^2; we take the
  // component with the largest share, oriented so that v . 1 > 0, and then
  // zero its negative loadings as Eq. 17 says. When the largest-eigenvalue
  // component is itself the agreement axis (the usual case, and every case
  // where the cues correlate positively) this is the paper's first
  // component. It differs when the largest-variance axis is a contrast
  // between cues: for two standardised cues with correlation r < 0 the
  // first axis is (1, -1)/sqrt 2, whose sign is arbitrary and whose zeroing
  // would keep one cue and drop the other at random; the agreement axis
  // (1, 1)/sqrt 2 keeps both. Ties (within 1e-9) go to the larger eigenvalue.
  Eigen::Index top = m - 1;  // eigenvalues ascending
  double best_share = -1;
  for (Eigen::Index k = m - 1; axis == FusionAxis::kAgreement && k >= 0; --k) {
    const double s = es.eigenvectors().col(k).sum();
    const double share = std::max(0.0, es.eigenvalues()(k)) * s * s;
    if (share > best_share + 1e-9) {
      best_share = share;
      top = k;
    }
  }
  Eigen::VectorXd v = es.eigenvectors().col(top);
  if (v.sum() < 0) v = -v;
  out.lambda = std::max(0.0, es.eigenvalues()(top));
  for (int a = 0; a < m; ++a) out.coeff[std::size_t(active[std::size_t(a)])] = std::max(0.0, v(a));
  // Eq. 17.
  const double shift = 2.0 * std::sqrt(out.lambda);
  for (std::size_t i = 0; i < n; ++i) {
    double V = shift;
    for (int a = 0; a < m; ++a) {
      const int c = active[std::size_t(a)];
      const double z = Z(Eigen::Index(i), a);
      (c == kL ? out.VL : c == kH ? out.VH : out.VC)[i] = z;
      V += out.coeff[std::size_t(c)] * z;
    }
    out.V[i] = V;
  }
  return out;
}

}  // namespace tagalong::tracking
