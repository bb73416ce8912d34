#include "mapping/trajectory_builder.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>

#include "mapping/free_space_violations.hpp"
#include "mapping/odometry_fusion.hpp"
#include "mapping/scan_score.hpp"

namespace tagalong::mapping {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr std::size_t kMaxMessages = 20;

// CPU time of this thread in ms: on a machine shared with other jobs the
// wall clock measures the neighbours; "per pair on one core" is CPU time.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

void note(std::vector<std::string>& messages, const std::string& m) {
  if (messages.size() < kMaxMessages) messages.push_back(m);
}
bool finite(const Pose2& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad); }
}  // namespace

const char* matcher_name(Matcher m) {
  switch (m) {
    case Matcher::Odometry: return "odometry";
    case Matcher::PlIcp: return "icp";
    case Matcher::PclIcp: return "pcl_icp";
  }
  return "?";
}

std::vector<Pose2> odometry_increments(const Log& log, const MappingOptions& opt, TrajectoryWarnings& w,
                                       std::vector<std::string>& messages, std::vector<std::uint8_t>* trusted,
                                       std::vector<Pose2>* raw) {
  const std::size_t n = log.scans.size();
  std::vector<Pose2> inc(n, Pose2());
  if (trusted) trusted->assign(n, 0);
  if (raw) raw->assign(n, Pose2(NAN, NAN, NAN));
  if (log.scan_odometry.size() != n) {
    if (n > 1) {
      w.no_odometry = 1;
      note(messages, "log has no odometry per scan: every step seeded with the last motion");
    }
    return inc;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const Pose2& a = log.scan_odometry[k - 1];
    const Pose2& b = log.scan_odometry[k];
    Pose2 u = finite(a) && finite(b) ? a.between(b) : Pose2(NAN, 0, 0);
    if (raw) (*raw)[k] = u;
    if (!finite(u) || u.translation().norm() > opt.odometry_jump_m ||
        std::abs(u.theta_rad) > opt.odometry_jump_deg * kDeg) {
      ++w.odometry_jumps;
      // A turn beyond the bound with a plausible translation is seeded with
      // itself (build_trajectory), any other jump with the last motion.
      const bool turn_only = finite(u) && u.translation().norm() <= opt.odometry_jump_m;
      note(messages, "scan " + std::to_string(k) + ": odometry jump (" + std::to_string(u.translation().norm()) + " m, " +
                         std::to_string(u.theta_rad * 180.0 / M_PI) + " deg), step seeded with " +
                         (turn_only ? "the logged turn, not trusted" : "the last motion"));
      u = Pose2();
    } else if (trusted) {
      (*trusted)[k] = 1;
    }
    inc[k] = u;
  }
  return inc;
}

Pose2 turned_odometry_seed(const Pose2& odometry, double theta_rad) {
  // Turning at a constant rate, the chord of the arc points half the turn
  // ahead of the start: a turn that the odometry got wrong by d turns its
  // translation by d / 2.
  const double h = 0.5 * wrap_angle(theta_rad - odometry.theta_rad);
  const double c = std::cos(h), s = std::sin(h);
  return {c * odometry.x_m - s * odometry.y_m, s * odometry.x_m + c * odometry.y_m, theta_rad};
}

namespace {
// The scan with the beams that hit one of `people` (base frame) made invalid.
LaserScan without_people(const LaserScan& scan, const std::vector<Eigen::Vector2d>& people, double radius_m) {
  LaserScan s = scan;
  if (s.valid.size() != s.size()) s.valid.assign(s.size(), 1);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.valid[i] || !std::isfinite(s.ranges_m[i])) continue;
    const Eigen::Vector2d p = s.mount * s.point(i);
    for (const auto& q : people)
      if ((p - q).squaredNorm() <= radius_m * radius_m) s.valid[i] = 0;
  }
  return s;
}
}  // namespace

namespace {
// A new keyframe k at a place passed before: the points of the old
// keyframes near it (at least revisit.min_path_m driven ago, within
// revisit.radius_m) seen from k's pose, nearest per beam of k's own scan,
// form a virtual scan of the old passes (the outward way seen from the way
// back: behind the robot too, which no single old keyframe facing the other
// way sees). A good match of k against it that moves k by less than the
// bounds places k there. Returns whether it did.
template <class OldKeys>
bool revisit(const OldKeys& old_keys, const LaserScan& like, const ScanPoints& cur, std::size_t k, double path_m,
             TrajectoryResult& res, const MappingOptions& opt) {
  const RevisitOptions& rv = opt.revisit;
  const Pose2 here = res.poses[k];
  const Pose2 to_sensor = (here * like.mount).inverse();
  LaserScan v = like;
  std::fill(v.ranges_m.begin(), v.ranges_m.end(), INFINITY);
  const double inc = like.angle_increment_rad;
  if (!(std::abs(inc) > 0)) return false;
  // The nearest few old keyframes (the cost stays bounded where every scan
  // is a keyframe and the robot passes a place many times).
  std::vector<std::pair<double, const typename OldKeys::value_type*>> near;
  for (const auto& o : old_keys) {
    if (path_m - o.path_m < rv.min_path_m) break;  // in driving order: the rest are nearer
    const double d = (res.poses[o.k].translation() - here.translation()).norm();
    if (d <= rv.radius_m) near.emplace_back(d, &o);
  }
  if (near.empty()) return false;
  const std::size_t keep = std::min(near.size(), std::size_t(rv.max_keyframes));
  std::partial_sort(near.begin(), near.begin() + long(keep), near.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  near.resize(keep);
  // What changed between the passes is no part of either view: an old point
  // where the new keyframe's laser now sees through (something since gone),
  // and a new point where an old keyframe's laser saw through (something
  // since come: return_obstacle's bin, seen on the way back only; in a
  // corridor its face is all that pins the length, and matched to nothing
  // of the old passes it pulled return_obstacle-9 (seed 5) 4 cm along it).
  const double changed_m = rv.changed_margin_m;
  const Pose2 to_base = here.inverse();
  for (const auto& [d, op] : near) {
    const auto& o = *op;
    const Pose2 t = to_sensor * res.poses[o.k], b = to_base * res.poses[o.k];
    for (const auto& p : o.pts.pts) {
      if (changed_m > 0 && in_seen_free_space(cur, b * p, changed_m)) continue;
      const Eigen::Vector2d q = t * p;
      const long j = std::lround((std::atan2(q.y(), q.x()) - like.angle_min_rad) / inc);
      if (j < 0 || j >= long(v.size())) continue;
      v.ranges_m[std::size_t(j)] = std::min(v.ranges_m[std::size_t(j)], float(q.norm()));
    }
  }
  for (auto& r : v.ranges_m)
    if (!std::isfinite(r)) r = like.range_max_m;
  v.sanitize();
  std::optional<ScanPoints> same;  // cur without the points that came since
  if (changed_m > 0) {
    LaserScan now = like;
    if (now.valid.size() != now.size()) now.valid.assign(now.size(), 1);
    std::size_t came = 0;
    for (std::size_t i = 0; i < cur.size(); ++i)
      for (const auto& [d, op] : near)
        if (in_seen_free_space(op->pts, res.poses[op->k].between(here) * cur.pts[i], changed_m)) {
          now.valid[std::size_t(cur.beam[i])] = 0;
          ++came;
          break;
        }
    if (came > 0) same = prepare_scan(now, opt.points);
  }
  const ScanPoints& cur_same = same ? *same : cur;
  const ScanPoints old_view = prepare_scan(v, opt.points);
  if (int(old_view.size()) < opt.icp.min_correspondences || int(cur_same.size()) < opt.icp.min_correspondences)
    return false;
  const PlIcpResult r = match_plicp(old_view, cur_same, Pose2(), opt.icp);
  if (!r.ok || r.inlier_fraction < rv.min_inlier_fraction) return false;
  if (r.motion.translation().norm() > rv.max_correction_m || std::abs(r.motion.theta_rad) > rv.max_correction_deg * kDeg)
    return false;
  if (opt.match_free_space_margin >= 0 &&
      more_in_free_space(old_view, cur_same, Pose2(), r.motion, opt.match_free_space_margin))
    return false;
  // A match that sees one direction much worse than the other (a
  // corridor's length: its information there comes from the walls' noisy
  // normals, as at fusion.slide_sd_ratio) corrects only across it: facing
  // the other way on the way back, nothing pins the length of what the old
  // passes saw. return_obstacle-9 (seed 5): revisits moved the way back 1-2
  // cm along the corridor, the wrong way, leaving a wall cell in the
  // followed person's.
  Eigen::Vector2d t = r.motion.translation();
  if (opt.fusion.slide_sd_ratio > 0) {
    const WeakDirection w = weak_direction(r.covariance.topLeftCorner<2, 2>(), opt.fusion.slide_sd_ratio);
    if (w.weak) t = t.dot(w.strong) * w.strong;
  }
  const Pose2 part(rv.gain * t.x(), rv.gain * t.y(), rv.gain * r.motion.theta_rad);
  res.poses[k] = here * part;
  res.increments[k] = res.poses[k - 1].between(res.poses[k]);
  res.reports[k].revisited_scan = long(near.front().second->k);
  return true;
}
}  // namespace

TrajectoryResult build_trajectory(const Log& log, Matcher matcher, const MappingOptions& opt,
                                  const PeopleAt& tracked_people) {
  TrajectoryResult res;
  res.matcher = matcher;
  const std::size_t n = log.scans.size();
  std::vector<std::uint8_t> trusted;
  std::vector<Pose2> raw_odo;
  const std::vector<Pose2> odo = odometry_increments(log, opt, res.warnings, res.messages, &trusted, &raw_odo);
  res.increments = odo;
  res.poses.assign(n, Pose2());
  if (n == 0) return res;
  if (log.scan_odometry.size() == n && finite(log.scan_odometry[0])) res.poses[0] = log.scan_odometry[0];
  if (matcher != Matcher::Odometry && n > 1) {
    // Each scan is matched against the keyframe (the last scan that started
    // one), not always the previous scan: a match's error (~3 mm, 0.03 deg on
    // the simulated 10 Hz logs, about the same whatever the gap up to ~0.3 m)
    // is then paid once per keyframe instead of once per scan. A new keyframe
    // starts once the robot has moved opt.keyframe_trans_m or turned
    // opt.keyframe_rot_deg from it, or when a match failed.
    ScanPoints key;
    std::optional<ScanScoreField> key_score;  // built on first use, once per keyframe
    std::size_t key_k = 0;
    bool key_trusted = true;  // every odometry step since the keyframe trusted
    res.reports.assign(n, PairReport());
    double ms = 0;
    long iters = 0;
    // The motion from the keyframe, filtered (mapping/odometry_fusion.hpp).
    KeyframeMotionFilter motion_filter(opt.fusion);
    // Against an older keyframe the seed's unseen direction (a corridor's
    // length) is our own pose of k-1 plus one odometry step: better than the
    // correlative score, which fades with the distance from the keyframe and
    // prefers an aliased place nearer to it (paper_corridor-10 scan 304
    // jumped back 0.52 m, its doors ~0.5 m apart). There the degenerate
    // direction stays at the seed.
    PlIcpOptions icp_older = opt.icp;
    icp_older.degenerate_score_margin = -1;
    // Every keyframe so far, for places passed before (opt.revisit).
    struct OldKey {
      std::size_t k;
      double path_m;  // driven up to it
      ScanPoints pts;
    };
    std::vector<OldKey> old_keys;
    double path_m = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t0 = thread_cpu_ms();
      const std::vector<Eigen::Vector2d> people = tracked_people ? tracked_people(k) : std::vector<Eigen::Vector2d>{};
      std::optional<LaserScan> seen;  // the scan without the tracked people's beams, when there are any
      if (!people.empty()) seen = without_people(log.scans[k], people, opt.grid.followed_person_radius_m);
      const LaserScan& scan_k = seen ? *seen : log.scans[k];
      ScanPoints cur = prepare_scan(scan_k, opt.points);
      bool new_key = k == 0;
      if (k > 0) {
        PairReport& rep = res.reports[k];
        rep.reference_scan = key_k;
        // Without trusted odometry (a jump, none at all) the last step's
        // motion is a better guess than standing still (constant velocity):
        // it is also what a corridor's unseen direction is put back to.
        // A turn beyond odometry_jump_deg with a plausible translation is
        // still the best seed there is (csail 328: 108 deg between scans
        // 0.8 m apart; from the last motion the corridor's unseen direction
        // stayed 0.22 m off), though not trusted to bound the match.
        const bool turn_jump = !trusted[k] && finite(raw_odo[k]) && raw_odo[k].translation().norm() <= opt.odometry_jump_m;
        const Pose2 step_seed = trusted[k] || k < 2 ? odo[k] : turn_jump ? raw_odo[k] : res.increments[k - 1];
        key_trusted = key_trusted && trusted[k];
        motion_filter.predict(res.poses[key_k].between(res.poses[k - 1]), odo[k]);
        // Keyframe -> k: our estimate to k-1, then the step's seed. At a gap
        // of one scan this is the step's seed itself.
        const Pose2 seed = key_k + 1 == k ? step_seed : res.poses[key_k].between(res.poses[k - 1]) * step_seed;
        Pose2 u = seed;
        bool ok = false;
        Eigen::Matrix3d match_cov = Eigen::Matrix3d::Constant(NAN);
        double match_seed_score = NAN, match_score = NAN;
        const bool enough = int(cur.size()) >= opt.icp.min_correspondences &&
                            int(key.size()) >= opt.icp.min_correspondences;
        if (!enough) {
          rep.failure = "too few valid beams";
          ++res.warnings.bad_scans;
          note(res.messages, "scan " + std::to_string(k) + ": too few valid beams (" + std::to_string(cur.size()) +
                                 "), step on odometry");
        } else if (matcher == Matcher::PlIcp) {
          PlIcpResult r = match_plicp(key, cur, seed, key_k + 1 < k ? icp_older : opt.icp);
          if (r.ok && r.degenerate && key_k + 1 == k && trusted[k] && opt.degenerate_rematch_turn_deg > 0 &&
              std::abs(wrap_angle(r.motion.theta_rad - seed.theta_rad)) >= opt.degenerate_rematch_turn_deg * kDeg) {
            // The unseen direction was left at the odometry's translation,
            // which the odometry integrated along its own, wrong, heading.
            const PlIcpResult again = match_plicp(key, cur, turned_odometry_seed(seed, r.motion.theta_rad), opt.icp);
            if (again.ok) {
              const int it = r.iterations;
              r = again;
              r.iterations += it;
            }
          }
          iters += r.iterations;
          rep.degenerate = r.degenerate;
          rep.hypotheses = r.hypotheses_tried;
          rep.iterations = r.iterations;
          rep.inlier_fraction = r.inlier_fraction;
          rep.residual_m = r.residual_m;
          rep.failure = r.failure;
          match_cov = r.covariance;
          match_seed_score = r.seed_score;
          match_score = r.match_score;
          if (r.ok) {
            u = r.motion;
            ok = true;
            if (r.degenerate) ++res.warnings.degenerate;
          } else {
            note(res.messages, "scan " + std::to_string(k) + ": ICP failed (" + r.failure + "), step on odometry");
          }
        } else {
          const PclIcpResult r = match_pcl_icp(key, cur, seed, opt.pcl_icp);
          if (r.ok) {
            u = r.motion;
            ok = true;
          } else {
            rep.failure = "PCL ICP did not converge";
            note(res.messages, "scan " + std::to_string(k) + ": PCL ICP did not converge, step on odometry");
          }
        }
        ms += thread_cpu_ms() - t0;
        ++res.pairs;
        if (ok) {
          const Pose2 corr = seed.between(u);
          const bool strong = matcher == Matcher::PlIcp && rep.residual_m <= opt.strong_match_residual_m &&
                              rep.inlier_fraction >= opt.strong_match_inlier_fraction;
          // Without trusted odometry there is nothing to bound the match by.
          const double max_corr_m =
              std::min(opt.max_correction_m, opt.max_correction_base_m + opt.max_correction_per_m * seed.translation().norm());
          if (!finite(u) || (key_trusted && (corr.translation().norm() > max_corr_m ||
                                             (!strong && std::abs(corr.theta_rad) > opt.max_correction_deg * kDeg)))) {
            rep.failure = "correction beyond bounds";
            note(res.messages, "scan " + std::to_string(k) + ": match too far from odometry, step on odometry");
            ok = false;
          } else if (key_trusted && !strong && opt.weak_overlay_score > 0 &&
                     std::abs(corr.theta_rad) > opt.weak_overlay_max_correction_deg * kDeg) {
            // Turning trusted odometry by this much takes scans that overlay
            // (fhw scan 59: a 63 deg turn, the match 21 deg off the odometry
            // that had it right, at a score of 0.24).
            if (!key_score) key_score.emplace(key, opt.icp.score);
            if (key_score->score(cur, u) < opt.weak_overlay_score) {
              rep.failure = "large turn on a weak overlay";
              note(res.messages, "scan " + std::to_string(k) + ": large turn on a weak overlay, step on odometry");
              ok = false;
            }
          }
        }
        // Against an older keyframe the seed is our own matched pose of k-1
        // plus one odometry step, itself good: a match that overlays the
        // scans clearly worse than it has slid (a corridor's doors every
        // metre: occlusion-5 scan 208 slid 0.18 m, score 0.60 against 0.79 at
        // the seed). At a gap of one scan the seed is bare odometry and this
        // is not asked (nor paid for).
        if (ok && key_k + 1 < k && opt.keyframe_seed_score_margin >= 0) {
          if (!key_score) key_score.emplace(key, opt.icp.score);
          if (key_score->score(cur, seed) > key_score->score(cur, u) + opt.keyframe_seed_score_margin) {
            rep.failure = "overlays worse than its seed";
            note(res.messages, "scan " + std::to_string(k) + ": match overlays worse than its seed, step on odometry");
            ok = false;
          }
        }
        // Matched to the previous scan, a poor match (its first try below
        // good_inlier_fraction: PLICP compared rotation hypotheses by the
        // overlay score) that overlays the scans worse than trusted
        // odometry does is no correction of it (fhw 315: 0.45 m off,
        // odometry 0.16 m; score 0.125 against odometry's 0.144).
        if (ok && key_k + 1 == k && key_trusted && rep.hypotheses > 1 &&
            std::isfinite(match_seed_score) && std::isfinite(match_score) &&
            match_seed_score > match_score + opt.poor_match_seed_score_margin) {
          rep.failure = "poor match overlays worse than odometry";
          note(res.messages, "scan " + std::to_string(k) + ": poor match overlays worse than odometry, step on odometry");
          ok = false;
        }
        // A match that lays more of the scans where the other laser saw
        // through than trusted odometry does has turned or slid into a wall
        // (csail 53: 39 points in seen-free space at the match, 12.7 deg off,
        // 1 at odometry, 3.2 deg off; every seed converged to the match).
        if (ok && key_trusted && opt.match_free_space_margin >= 0) {
          if (more_in_free_space(key, cur, seed, u, opt.match_free_space_margin)) {
            rep.failure = "match in seen-free space";
            note(res.messages, "scan " + std::to_string(k) + ": match lays points in seen-free space, step on odometry");
            ok = false;
          }
        }
        // The match fused with the odometry from the keyframe by their
        // information: a direction the scans hardly see (a corridor's length,
        // occlusion-2 slid 0.6 m along one without being flagged degenerate)
        // follows the odometry.
        if (ok && matcher == Matcher::PlIcp && key_trusted && opt.fusion.enabled) {
          const double t1 = thread_cpu_ms();
          const FusedStep f = motion_filter.update(u, match_cov);
          u = f.motion;
          rep.fused = f.fused;
          if (f.fused) ++res.fused;
          else ++res.fusion_gated;
          if (f.slid) ++res.fusion_slid;
          ms += thread_cpu_ms() - t1;
        }
        if (!ok && enough) ++res.warnings.match_failed;
        rep.matched = ok;
        if (ok) {
          res.poses[k] = res.poses[key_k] * u;
          res.increments[k] = key_k + 1 == k ? u : res.poses[k - 1].between(res.poses[k]);
        } else {
          res.increments[k] = step_seed;
          res.poses[k] = res.poses[k - 1] * step_seed;
        }
        const Pose2 from_key = res.poses[key_k].between(res.poses[k]);
        new_key = !ok || from_key.translation().norm() >= opt.keyframe_trans_m ||
                  std::abs(from_key.theta_rad) >= opt.keyframe_rot_deg * kDeg;
        path_m += res.increments[k].translation().norm();
        if (new_key && matcher == Matcher::PlIcp && opt.revisit.min_path_m >= 0 && int(cur.size()) >= opt.icp.min_correspondences) {
          const double t1 = thread_cpu_ms();
          if (revisit(old_keys, scan_k, cur, k, path_m, res, opt)) ++res.revisits;
          ms += thread_cpu_ms() - t1;
        }
      }
      if (new_key && matcher == Matcher::PlIcp && opt.revisit.min_path_m >= 0) old_keys.push_back({k, path_m, cur});
      if (new_key) {
        key_score.reset();
        key = std::move(cur);
        key_k = k;
        key_trusted = true;
        motion_filter.reset();
      }
    }
    res.match_ms = ms;
    res.iterations_mean = res.pairs ? double(iters) / double(res.pairs) : 0.0;
    return res;
  }
  for (std::size_t k = 1; k < n; ++k) res.poses[k] = res.poses[k - 1] * res.increments[k];
  return res;
}

}  // namespace tagalong::mapping
