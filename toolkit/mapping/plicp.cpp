#include "mapping/plicp.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <optional>
#include <Eigen/Eigenvalues>


namespace tagalong::mapping {
namespace {

struct Pair {
  int cur = 0, ref = 0;
  double trim2 = 0;   // squared rank for trimming (surface or point distance)
  double resid = 0;   // signed point-to-line
};

// Exact nearest reference point to y (reference base frame) within `gate`,
// searched outward from y's beam in the reference's angular order. A point on
// a ray at angle offset D from y's bearing is at least r*sin(D) away (r when
// D >= 90 deg), so each direction stops once that bound passes the best so
// far: the stop is kept as a beam offset, recomputed only when the best
// improves. `hint` (the last iteration's partner, or -1) primes the best so
// that the walk is short from the start; the result is the same.
int nearest_in_angular_order(const ScanPoints& ref, const Pose2& mount_inv, const Eigen::Vector2d& y,
                             double gate, double& best_d2, int hint = -1) {
  const Eigen::Vector2d ys = mount_inv * y;
  const double rq = ys.norm();
  const double aq = std::atan2(ys.y(), ys.x());
  const double inc = ref.angle_increment_rad;
  const int nb = ref.beams;
  const double jf = (aq - ref.angle_min_rad) / inc;  // y's fractional beam
  const int j0 = std::clamp(int(std::lround(jf)), 0, nb - 1);
  best_d2 = gate * gate;
  int best = -1;
  if (hint >= 0) {
    const double d2 = (ref.pts[hint] - y).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = hint;
    }
  }
  // Largest beam offset from jf that can still hold a point within best_d2.
  const double ainc = std::abs(inc);
  auto reach = [&](double d2) {
    const double b = std::sqrt(d2);
    return b >= rq ? double(nb) : std::asin(b / rq) / ainc;
  };
  double stop = reach(best_d2);
  for (int dir : {1, -1}) {
    for (int j = (dir > 0 ? j0 : j0 - 1); j >= 0 && j < nb; j += dir) {
      if (std::abs(double(j) - jf) > stop) break;
      const int k = ref.point_of_beam[j];
      if (k < 0) continue;
      const double d2 = (ref.pts[k] - y).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = k;
        stop = reach(d2);
      }
    }
  }
  return best;
}

// The correlative score of the pair, its lookup table built on first use
// (most pairs never need it).
class LazyScore {
 public:
  LazyScore(const ScanPoints& ref, const ScanPoints& cur, const PlIcpOptions& opt) : ref_(ref), cur_(cur), opt_(opt) {}
  double operator()(const Pose2& motion) {
    if (!field_) field_.emplace(ref_, opt_.score);
    return field_->score(cur_, motion);
  }
  bool built() const { return field_.has_value(); }

 private:
  const ScanPoints& ref_;
  const ScanPoints& cur_;
  const PlIcpOptions& opt_;
  std::optional<ScanScoreField> field_;
};

PlIcpResult run_once(const ScanPoints& ref, const ScanPoints& cur, const Pose2& seed, const PlIcpOptions& opt,
                     const Pose2& prior, bool refine, LazyScore& score) {
  PlIcpResult res;
  Pose2 T = seed;
  const Pose2 mount_inv = ref.mount.inverse();
  std::vector<Pair> pairs;
  pairs.reserve(cur.size());
  std::vector<double> absres;
  std::vector<int> hint(cur.size(), -1);  // last iteration's partner per current point
  double gate = refine ? opt.max_corr_dist_end_m : opt.max_corr_dist_start_m;
  double L_used = 1.0;
  Eigen::Matrix3d H_last = Eigen::Matrix3d::Zero();
  bool degenerate = false;
  for (int it = 0; it < opt.max_iterations; ++it) {
    res.iterations = it + 1;
    pairs.clear();
    const double c = std::cos(T.theta_rad), s = std::sin(T.theta_rad);
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const Eigen::Vector2d& q = cur.pts[i];
      const Eigen::Vector2d y(T.x_m + c * q.x() - s * q.y(), T.y_m + s * q.x() + c * q.y());
      double d2 = 0;
      const int k = nearest_in_angular_order(ref, mount_inv, y, gate, d2, hint[i]);
      hint[i] = k;
      if (k < 0 || !ref.has_normal[k]) continue;
      const Eigen::Vector2d& n = ref.normal[k];
      const Eigen::Vector2d off = y - ref.pts[k];
      const double resid = n.dot(off);
      double trim2 = d2;
      if (opt.trim_by_surface_distance) {
        const double along = n.x() * off.y() - n.y() * off.x();  // t . off, t = (-n.y, n.x)
        const double beyond = std::max(0.0, std::abs(along) - double(along > 0 ? ref.reach_pos_m[k] : ref.reach_neg_m[k]));
        trim2 = resid * resid + beyond * beyond;
      }
      pairs.push_back({int(i), k, trim2, resid});
    }
    if (int(pairs.size()) < opt.min_correspondences) {
      res.failure = "too few correspondences (" + std::to_string(pairs.size()) + ")";
      res.correspondences = int(pairs.size());
      res.motion = T;
      return res;
    }
    // Trim the worst pairs.
    const std::size_t keep = std::max<std::size_t>(
        std::size_t(opt.min_correspondences), std::size_t(std::ceil(pairs.size() * (1.0 - opt.trim_fraction))));
    if (keep < pairs.size()) {
      std::nth_element(pairs.begin(), pairs.begin() + keep, pairs.end(),
                       [](const Pair& a, const Pair& b) { return a.trim2 < b.trim2; });
      pairs.resize(keep);
    }
    absres.resize(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) absres[k] = std::abs(pairs[k].resid);
    std::nth_element(absres.begin(), absres.begin() + absres.size() / 2, absres.end());
    // The robust scale follows the residuals but not below a share of the
    // gate: while the gate is wide, a feature still far from its place keeps
    // enough weight to pull the pose there (annealing, not a local minimum).
    const double scale =
        std::max({opt.cauchy_min_m, 1.5 * absres[absres.size() / 2], opt.cauchy_gate_share * gate});
    const double inv_s2 = 1.0 / (scale * scale);

    // Rotation is scaled by the RMS point distance so that the eigenvalues of
    // the information matrix compare metres with metres.
    double r2 = 0;
    for (const auto& p : pairs) {
      const Eigen::Vector2d& q = cur.pts[p.cur];
      r2 += q.squaredNorm();
    }
    const double L = std::max(0.1, std::sqrt(r2 / pairs.size()));
    // H: robustly weighted normal equations for the step. Hg: the same
    // without weights, the geometry alone, which decides degeneracy (a wrong
    // but informative feature is down-weighted, yet it is not a corridor).
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), Hg = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double sw = 0, swr2 = 0;
    for (const auto& p : pairs) {
      const Eigen::Vector2d& q = cur.pts[p.cur];
      const Eigen::Vector2d y(T.x_m + c * q.x() - s * q.y(), T.y_m + s * q.x() + c * q.y());
      const Eigen::Vector2d& n = ref.normal[p.ref];
      const Eigen::Vector3d J(n.x(), n.y(), (n.y() * y.x() - n.x() * y.y()) / L);
      const double w = 1.0 / (1.0 + p.resid * p.resid * inv_s2);
      const Eigen::Matrix3d JJ = J * J.transpose();
      Hg += JJ;
      H += w * JJ;
      g.noalias() += w * p.resid * J;
      sw += w;
      swr2 += w * p.resid * p.resid;
    }
    H_last = Hg;
    L_used = L;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Hg);
    const Eigen::Vector3d lam = es.eigenvalues();
    const double lmax = lam(2);
    if (!(lmax > 0) || !H.allFinite()) {
      res.failure = "singular information matrix";
      res.motion = T;
      return res;
    }
    // Solve in the subspace the scans can see; directions they cannot see
    // stay put (at the seed: odometry). While the gate is still wide the
    // pairs are partly wrong and a direction may look weak only for now:
    // there it is damped (Levenberg) rather than frozen, or the pose could
    // stick where the features that would fix it lie outside the final gate.
    const bool at_final_gate = gate <= opt.max_corr_dist_end_m + 1e-12;
    Eigen::Matrix<double, 3, Eigen::Dynamic> B(3, 3);
    int m = 0;
    degenerate = false;
    for (int k = 0; k < 3; ++k) {
      if (lam(k) < opt.degenerate_ratio * lmax) {
        degenerate = true;
        if (at_final_gate) continue;
      }
      B.col(m++) = es.eigenvectors().col(k);
    }
    B.conservativeResize(3, m);
    Eigen::MatrixXd Hb = B.transpose() * H * B;
    if (!at_final_gate) Hb.diagonal().array() += 1e-3 * H.trace();
    const Eigen::Vector3d delta = B * Hb.ldlt().solve(-(B.transpose() * g));
    const double dth = delta(2) / L;
    T = Pose2(delta(0), delta(1), dth) * T;
    res.residual_m = std::sqrt(swr2 / std::max(sw, 1e-12));
    // Coarse to fine: the gate narrows once the pose has settled at this one.
    if (delta.head<2>().norm() < opt.settle_trans_m && std::abs(dth) < opt.settle_rot_rad)
      gate = std::max(opt.max_corr_dist_end_m, gate * opt.gate_shrink);
    if (at_final_gate && delta.head<2>().norm() < opt.converge_trans_m && std::abs(dth) < opt.converge_rot_rad) {
      res.converged = true;
      break;
    }
  }
  res.motion = T;
  if (degenerate && !refine) {
    // The coarse iterations may have slid along the direction the scans
    // cannot see (a corridor with doors every metre): put that component
    // back at the odometry prior and refine the others at the final gate.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eg(H_last);
    const Eigen::Vector3d d(prior.x_m - T.x_m, prior.y_m - T.y_m, wrap_angle(prior.theta_rad - T.theta_rad) * L_used);
    Eigen::Vector3d back = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (eg.eigenvalues()(k) < opt.degenerate_ratio * eg.eigenvalues()(2)) {
        const Eigen::Vector3d v = eg.eigenvectors().col(k);
        back += v * v.dot(d);
      }
    const Pose2 reset(T.x_m + back(0), T.y_m + back(1), wrap_angle(T.theta_rad + back(2) / L_used));
    PlIcpResult again = run_once(ref, cur, reset, opt, prior, true, score);
    again.iterations += res.iterations;
    if (opt.degenerate_score_margin >= 0) {
      // The information test says the scans cannot see this direction; the
      // correlative score may disagree (a door frame, the corridor's end):
      // keep the pose the scans converged to when it scores clearly better.
      PlIcpResult kept = run_once(ref, cur, T, opt, prior, true, score);
      const int it = again.iterations + kept.iterations;
      if (kept.ok && (!again.ok || score(kept.motion) > score(again.motion) + opt.degenerate_score_margin)) again = kept;
      again.iterations = it;
    }
    return again;
  }
  // Final report at the final gate and pose.
  int inl = 0;
  double sr2 = 0;
  const double c = std::cos(T.theta_rad), s = std::sin(T.theta_rad);
  for (std::size_t i = 0; i < cur.size(); ++i) {
    const Eigen::Vector2d& q = cur.pts[i];
    const Eigen::Vector2d y(T.x_m + c * q.x() - s * q.y(), T.y_m + s * q.x() + c * q.y());
    double d2 = 0;
    const int k = nearest_in_angular_order(ref, mount_inv, y, opt.max_corr_dist_end_m, d2);
    if (k < 0) continue;
    ++inl;
    const double r = ref.has_normal[k] ? ref.normal[k].dot(y - ref.pts[k]) : std::sqrt(d2);
    sr2 += r * r;
  }
  res.correspondences = inl;
  res.inlier_fraction = cur.size() ? double(inl) / double(cur.size()) : 0.0;
  if (inl > 0) res.residual_m = std::sqrt(sr2 / inl);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(H_last);
  res.information_eigenvalues = es.eigenvalues();
  {
    // H_last is in the step's left perturbation (dx, dy, dtheta * L) of T;
    // (x, y, theta) of T move by A * (dx, dy, dtheta).
    const Eigen::Vector3d lam = es.eigenvalues().cwiseMax(1e-9 * std::max(es.eigenvalues()(2), 1e-12));
    const Eigen::Matrix3d cov_scaled = es.eigenvectors() * lam.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    Eigen::Matrix3d A;
    A << 1, 0, -T.y_m / L_used, 0, 1, T.x_m / L_used, 0, 0, 1 / L_used;
    const double s2 = std::max(res.residual_m * res.residual_m, 1e-8);
    res.covariance = s2 * A * cov_scaled * A.transpose();
  }
  res.degenerate = degenerate;
  if (degenerate) res.degenerate_direction = es.eigenvectors().col(0);
  if (inl < opt.min_correspondences || res.inlier_fraction < opt.min_inlier_fraction) {
    res.failure = "little overlap (inlier fraction " + std::to_string(res.inlier_fraction) + ")";
    return res;
  }
  res.ok = true;
  return res;
}

bool better(const PlIcpResult& a, const PlIcpResult& b, const PlIcpOptions& opt, LazyScore& score) {
  if (a.ok != b.ok) return a.ok;
  if (opt.hypothesis_by_score) return score(a.motion) > score(b.motion);
  if (std::abs(a.inlier_fraction - b.inlier_fraction) > 0.02) return a.inlier_fraction > b.inlier_fraction;
  return a.residual_m < b.residual_m;
}

}  // namespace

PlIcpResult match_plicp(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed,
                        const PlIcpOptions& opt) {
  const int min_pts = std::max(3, opt.min_correspondences);
  if (int(reference.size()) < min_pts || int(current.size()) < min_pts || reference.beams == 0 ||
      !(std::abs(reference.angle_increment_rad) > 0)) {
    PlIcpResult r;
    r.motion = seed;
    r.failure = "too few valid beams (reference " + std::to_string(reference.size()) + ", current " +
                std::to_string(current.size()) + ")";
    return r;
  }
  LazyScore score(reference, current, opt);
  PlIcpResult best = run_once(reference, current, seed, opt, seed, false, score);
  best.hypotheses_tried = 1;
  int iters = best.iterations, tried = 1;
  if (!best.ok || best.inlier_fraction < opt.good_inlier_fraction) {
    // Nearest rotations first; stop once one is good and beats the rest
    // (most poor first tries are fixed by +-10 deg: the others cost time).
    bool done = false;
    for (int k = 1; k <= opt.hypothesis_rot_count && !done; ++k) {
      for (int sgn : {1, -1}) {
        const double off = sgn * k * opt.hypothesis_rot_step_deg * M_PI / 180.0;
        PlIcpResult r = run_once(reference, current, Pose2(seed.x_m, seed.y_m, wrap_angle(seed.theta_rad + off)), opt,
                                 seed, false, score);
        iters += r.iterations;
        ++tried;
        if (better(r, best, opt, score)) best = r;
      }
      done = opt.hypothesis_early_stop && best.ok && best.inlier_fraction >= opt.good_inlier_fraction;
    }
  }
  best.iterations = iters;
  best.hypotheses_tried = tried;
  if (!best.ok) best.motion = seed;
  if (score.built()) {  // two lookups per point: the field is paid for already
    best.seed_score = score(seed);
    best.match_score = score(best.motion);
  }
  return best;
}

}  // namespace tagalong::mapping
