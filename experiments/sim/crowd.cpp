#include "experiments/sim/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tagalong::sim {

Crowd::Crowd(const std::vector<PersonMotion>& people, const World& world, AvoidanceOptions o)
    : people_(people), world_(world), o_(o), offset_(people.size(), Eigen::Vector2d::Zero()),
      vel_(people.size(), Eigen::Vector2d::Zero()) {
  // Distance to walls from OpenCV's exact Euclidean distance transform of the
  // free cells (unknown counts as wall).
  const OccupancyGrid& g = world.grid;
  cv::Mat free(g.height, g.width, CV_8U);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) free.at<std::uint8_t>(iy, ix) = g.at(ix, iy) == Cell::Free ? 255 : 0;
  cv::distanceTransform(free, dist_m_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  dist_m_ *= g.resolution_m;
}

double Crowd::wall_distance(const Eigen::Vector2d& p, Eigen::Vector2d& away) const {
  const OccupancyGrid& g = world_.grid;
  const Eigen::Vector2i c = g.cell_of(p);
  auto d = [&](int ix, int iy) {
    ix = std::clamp(ix, 0, g.width - 1);
    iy = std::clamp(iy, 0, g.height - 1);
    return double(dist_m_.at<float>(iy, ix));
  };
  if (!g.in_bounds(c.x(), c.y())) {
    away.setZero();
    return 0;
  }
  // Central differences: the gradient points away from the nearest wall.
  away = Eigen::Vector2d(d(c.x() + 1, c.y()) - d(c.x() - 1, c.y()), d(c.x(), c.y() + 1) - d(c.x(), c.y() - 1));
  const double n = away.norm();
  if (n > 1e-9) away /= n;
  return d(c.x(), c.y());
}

void Crowd::step(double t, double dt, const Eigen::Vector2d& robot) {
  const std::size_t n = people_.size();
  std::vector<PersonPose> now(n);
  for (std::size_t i = 0; i < n; ++i) {
    now[i] = people_[i].at(t);
    if (!now[i].exists) offset_[i].setZero(), vel_[i].setZero();
    else now[i].pos_m += offset_[i];
  }
  if (!o_.enabled) return;
  std::vector<Eigen::Vector2d> acc(n, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if (!now[i].exists) continue;
    const Eigen::Vector2d p = now[i].pos_m;
    const Eigen::Vector2d v = now[i].vel_mps + vel_[i];
    const double speed = v.norm();
    const Eigen::Vector2d dir = speed > 0.05 ? Eigen::Vector2d(v / speed) : Eigen::Vector2d::Zero();
    const Eigen::Vector2d right(dir.y(), -dir.x());
    Eigen::Vector2d& a = acc[i];
    auto repel = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& vq, double contact_m) {
      Eigen::Vector2d d = p - q;
      double dist = d.norm();
      if (dist > contact_m + 4.0) return;
      if (dist < 1e-6) d = -right, dist = 1e-6;
      const Eigen::Vector2d nrm = d / dist;
      // Anisotropy: what is ahead (cos = 1) counts fully, what is behind by lambda.
      const double cos_phi = -nrm.dot(dir);
      const double w = o_.rear_weight + (1 - o_.rear_weight) * 0.5 * (1 + cos_phi);
      a += o_.strength_mps2 * std::exp((contact_m - dist) / o_.range_m) * w * nrm;
      // Anticipation (a velocity-obstacle flavour): repel from where the two
      // will be closest within the horizon, so walkers start to dodge
      // before they meet rather than at contact.
      const Eigen::Vector2d vrel = v - vq;
      const double vv = vrel.squaredNorm();
      if (vv < 1e-6) return;
      const double tca = std::clamp(-d.dot(vrel) / vv, 0.0, o_.horizon_s);
      if (tca <= 0) return;
      Eigen::Vector2d dca = d + tca * vrel;
      double dmin = dca.norm();
      if (dmin < 1e-3) dca = -right, dmin = 1e-3;  // dead ahead: pass on the right
      const double f = o_.strength_mps2 * std::exp((contact_m - dmin) / o_.range_m) * w;
      a += f * (dca / dmin);
      // Meeting head-on, both also step to their right, so they do not stall.
      if (cos_phi > 0.5) a += 0.5 * f * right;
    };
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && now[j].exists) repel(now[j].pos_m, now[j].vel_mps + vel_[j], 2 * o_.person_radius_m);
    repel(robot, Eigen::Vector2d::Zero(), o_.person_radius_m + o_.robot_radius_m);
    for (const Obstacle& ob : world_.obstacles) {
      if (!ob.present(t)) continue;
      const double e = 1e-3, d0 = ob.signed_distance(p.x(), p.y());
      if (d0 > o_.person_radius_m + 8 * o_.range_m) continue;
      Eigen::Vector2d g((ob.signed_distance(p.x() + e, p.y()) - d0) / e, (ob.signed_distance(p.x(), p.y() + e) - d0) / e);
      if (g.norm() > 1e-9) g.normalize();
      a += o_.strength_mps2 * std::exp((o_.person_radius_m - d0) / o_.range_m) * g;
    }
    Eigen::Vector2d away;
    const double dw = wall_distance(p, away);
    a += o_.wall_strength_mps2 * std::exp((o_.person_radius_m - dw) / o_.wall_range_m) * away;
    a += -o_.spring_per_s2 * offset_[i] - o_.damping_per_s * vel_[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!now[i].exists) continue;
    vel_[i] += dt * acc[i];
    const double s = vel_[i].norm();
    if (s > o_.max_speed_mps) vel_[i] *= o_.max_speed_mps / s;
    offset_[i] += dt * vel_[i];
    const double m = offset_[i].norm();
    if (m > o_.max_offset_m) offset_[i] *= o_.max_offset_m / m;
  }
}

PersonPose Crowd::pose(std::size_t i, double t) const {
  PersonPose p = people_[i].at(t);
  if (!p.exists) return p;
  p.pos_m += offset_[i];
  p.legs_m[0] += offset_[i];
  p.legs_m[1] += offset_[i];
  p.vel_mps += vel_[i];
  return p;
}

}  // namespace tagalong::sim
