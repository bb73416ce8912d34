#include "robot/mission.hpp"

#include <cmath>
#include <ctime>

#include "control/follow_controller.hpp"
#include "control/velocity_limits.hpp"
#include "core/error.hpp"

namespace tagalong::robot {

const char* to_string(MissionPhase p) {
  switch (p) {
    case MissionPhase::Idle: return "idle";
    case MissionPhase::Follow: return "follow";
    case MissionPhase::Return: return "return";
    case MissionPhase::Home: return "home";
    case MissionPhase::Failed: return "failed";
  }
  return "?";
}

namespace {
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}
}  // namespace

Mission::Mission(MissionOptions o, std::optional<CameraModel> camera, std::shared_ptr<tracking::RegionScorer> hog)
    : o_(std::move(o)), tracker_(o_.tracker, std::move(camera), std::move(hog)), follower_(o_.control) {}

void Mission::record(const SensorFrame& f) {
  rec_.scans.push_back(f.scan);
  all_odometry_ = all_odometry_ && f.odometry.has_value();
  rec_.scan_odometry.push_back(f.odometry.value_or(Pose2()));
  std::vector<Eigen::Vector2d> seen;
  if (last_ && !last_->lost) seen.push_back(last_->estimate_m);
  people_.push_back(std::move(seen));
}

void Mission::start(const SensorFrame& f, const Eigen::Vector2d& target_base_m) {
  if (phase_ != MissionPhase::Idle) throw RuntimeError("mission: start() called twice");
  if (!target_base_m.allFinite()) throw InputError("", "target", "the person's start position is not finite");
  tracker_.start(f.scan, f.bgr, target_base_m);
  prev_odom_ = f.odometry;
  phase_ = MissionPhase::Follow;
  last_.reset();
  rec_ = Log();
  rec_.info.format = "mission";
  people_.clear();
  record(f);
  people_.back() = {target_base_m};
}

control::Twist Mission::limited(const control::Twist& cmd, double dt) {
  cmd_ = control::limit_twist(o_.control, cmd, cmd_, dt);
  return cmd_;
}

void Mission::fail(std::string why) {
  phase_ = MissionPhase::Failed;
  message_ = std::move(why);
  cmd_ = {};
}

control::Twist Mission::step(const SensorFrame& f, double dt) {
  if (!(dt > 0) || !std::isfinite(dt) || dt > 5.0) dt = 0.1;  // bad stamps: assume 10 Hz
  if (phase_ == MissionPhase::Follow) {
    std::optional<Pose2> ego;
    if (prev_odom_ && f.odometry) ego = prev_odom_->between(*f.odometry);
    prev_odom_ = f.odometry;
    last_ = tracker_.step(f.scan, f.bgr, ego ? &*ego : nullptr, dt);
    stats_.losses = tracker_.losses();
    stats_.recoveries = tracker_.recoveries();
    ++stats_.frames_followed;
    record(f);
    // A lost person is waited for, not chased.
    return limited(last_->lost ? control::Twist{} : control::follow_command(o_.control, last_->estimate_m), dt);
  }
  if (phase_ == MissionPhase::Return) {
    ++stats_.frames_returned;
    if (!f.odometry) {
      fail("no odometry on the way back: the robot cannot tell where it is on its map");
      return {};
    }
    const Pose2 inc = odom_prev_.between(*f.odometry);
    odom_prev_ = *f.odometry;
    if (localizer_) {
      const Localized l = localizer_->step(inc, dt, f.scan);
      pose_ = l.pose;
      stats_.frames_localized += l.corrected ? 1 : 0;
    } else {
      pose_ = pose_ * inc;
    }
    const std::vector<Eigen::Vector2i> cells = detector_->update(f.scan, pose_);
    stats_.new_obstacle_cells += cells.size();
    for (const auto& c : cells) stats_.new_obstacles_m.push_back(planner_->grid().cell_center(c.x(), c.y()));
    pending_.insert(pending_.end(), cells.begin(), cells.end());
    // Re-solve only when a new obstacle touches the way ahead; the others
    // wait in `pending_` and go into the map with the next re-solve.
    if (!pending_.empty() && blocks_path(cells)) {
      const planning::PlanResult r = planner_->add_obstacles_and_replan(pending_, pose_.translation());
      pending_.clear();
      stats_.replan_ms.push_back(r.solve.time_ms + r.descent_ms);
      if (!r.ok()) {
        fail(std::string("re-plan after a new obstacle: ") + planning::to_string(r.status) + ": " + r.message);
        return {};
      }
      follower_.set_path(r.path_m);
    }
    const control::Twist cmd = follower_.command(pose_);
    if (follower_.arrived()) phase_ = MissionPhase::Home;
    return limited(cmd, dt);
  }
  cmd_ = {};
  return {};
}

bool Mission::blocks_path(const std::vector<Eigen::Vector2i>& cells) const {
  const auto& path = follower_.path();
  const OccupancyGrid& g = planner_->grid();
  const double reach = o_.planning.robot_radius_m + 0.5 * g.resolution_m * std::sqrt(2.0) + o_.new_obstacle_path_margin_m;
  for (const auto& c : cells) {
    const Eigen::Vector2d p = g.cell_center(c.x(), c.y());
    for (std::size_t i = follower_.aim_index() > 0 ? follower_.aim_index() - 1 : 0; i < path.size(); ++i)
      if ((path[i] - p).norm() <= reach) return true;
  }
  return false;
}

bool Mission::begin_return() {
  if (phase_ != MissionPhase::Follow) throw RuntimeError(std::string("mission: begin_return() while ") + to_string(phase_));
  if (!all_odometry_) {
    // The builder then leans on the scans alone; the way back cannot.
    fail("no odometry on the way out: the robot cannot dead-reckon its way back");
    return false;
  }
  const double t0 = thread_cpu_ms();
  map_ = build_outward_map(rec_, people_, o_);
  stats_.map_ms = thread_cpu_ms() - t0;
  pose_ = map_->trajectory.poses.back();
  odom_prev_ = rec_.scan_odometry.back();
  const Eigen::Vector2d home = map_->trajectory.poses.front().translation();
  planner_.emplace(map_->grid, o_.planning);
  stats_.first_plan = planner_->plan(pose_.translation(), home);
  if (!stats_.first_plan.ok()) {
    fail(std::string("plan home: ") + planning::to_string(stats_.first_plan.status) + ": " + stats_.first_plan.message);
    return false;
  }
  detector_.emplace(map_->grid, o_.new_obstacles);
  if (o_.localize_on_return)
    localizer_.emplace(map_->grid, o_.mapping, o_.localize), localizer_->reset(pose_);
  follower_.set_path(stats_.first_plan.path_m);
  cmd_ = {};
  phase_ = MissionPhase::Return;
  return true;
}

}  // namespace tagalong::robot
