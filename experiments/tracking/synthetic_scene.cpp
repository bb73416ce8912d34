#include "experiments/tracking/synthetic_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/rng.hpp"

namespace tagalong::synth {

namespace {
constexpr double kLegRadius = 0.06;

// The two legs of a walking person: 0.1 m either side of the path, swinging
// +-0.15 m along it at about one stride per second.
void legs_of(const Person& p, double t, Eigen::Vector2d out[2]) {
  const Eigen::Vector2d c = position_at(p, t);
  const double speed = p.vel_mps.norm();
  const Eigen::Vector2d fwd = speed > 1e-6 ? Eigen::Vector2d(p.vel_mps / speed) : Eigen::Vector2d(-1, 0);
  const Eigen::Vector2d side(-fwd.y(), fwd.x());
  const double swing = speed > 1e-6 ? 0.15 * std::sin(2 * M_PI * t) : 0.0;
  out[0] = c + 0.1 * side + swing * fwd;
  out[1] = c - 0.1 * side - swing * fwd;
}

double ray_circle(const Eigen::Vector2d& d, const Eigen::Vector2d& c, double r) {
  const double b = d.dot(c), cc = c.squaredNorm() - r * r, disc = b * b - cc;
  if (disc < 0) return INFINITY;
  const double t = b - std::sqrt(disc);
  return t > 0 ? t : INFINITY;
}
}  // namespace

Eigen::Vector2d position_at(const Person& p, double t_s) { return p.start_m + p.vel_mps * t_s; }

LaserScan render_scan(const SceneOptions& o, double t_s, std::vector<std::int16_t>* owner, std::uint64_t seed) {
  LaserScan s;
  s.stamp_s = t_s;
  s.angle_min_rad = float(-o.fov_rad / 2);
  s.angle_increment_rad = float(o.fov_rad / (o.beams - 1));
  s.range_min_m = 0.05f;
  s.range_max_m = float(o.range_max_m);
  s.ranges_m.resize(std::size_t(o.beams));
  if (owner) owner->assign(std::size_t(o.beams), -1);
  Rng rng(seed);
  std::normal_distribution<double> noise(0.0, o.range_noise_m);
  std::vector<std::array<Eigen::Vector2d, 2>> legs(o.people.size());
  for (std::size_t k = 0; k < o.people.size(); ++k) legs_of(o.people[k], t_s, legs[k].data());
  for (int i = 0; i < o.beams; ++i) {
    const double a = s.angle_rad(std::size_t(i));
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = INFINITY;
    int who = -1;
    if (o.corridor_half_width_m > 0 && std::abs(d.y()) > 1e-9) {
      const double t = o.corridor_half_width_m / std::abs(d.y());
      best = t;
    }
    for (std::size_t k = 0; k < o.people.size(); ++k)
      for (const auto& c : legs[k]) {
        const double t = ray_circle(d, c, kLegRadius);
        if (t < best) {
          best = t;
          who = o.people[k].id;
        }
      }
    const double r = best + noise(rng);
    s.ranges_m[std::size_t(i)] = std::isfinite(best) && r < o.range_max_m ? float(r) : float(o.range_max_m);
    if (owner && r < o.range_max_m) (*owner)[std::size_t(i)] = std::int16_t(who);
  }
  s.sanitize();
  return s;
}

cv::Mat render_image(const SceneOptions& o, const CameraModel& cam, double t_s, std::uint64_t seed) {
  cv::Mat img(o.image_h, o.image_w, CV_8UC3);
  // Background: a floor/wall split in muted colours plus noise.
  img.rowRange(0, o.image_h / 2).setTo(cv::Scalar(150, 160, 165));
  img.rowRange(o.image_h / 2, o.image_h).setTo(cv::Scalar(110, 115, 120));
  cv::Mat n(img.size(), CV_8UC3);
  cv::setRNGSeed(int(seed & 0x7fffffff));
  cv::randn(n, cv::Scalar::all(0), cv::Scalar::all(6));
  img += n;
  std::vector<std::size_t> order(o.people.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return position_at(o.people[a], t_s).norm() > position_at(o.people[b], t_s).norm();
  });
  for (std::size_t k : order) {
    const Person& p = o.people[k];
    const Eigen::Vector2d c = position_at(p, t_s);
    const Eigen::Vector2d side = Eigen::Vector2d(-c.y(), c.x()).normalized() * (p.width_m / 2);
    const auto head = cam.project({c.x(), c.y(), p.height_m});
    const auto foot = cam.project({c.x(), c.y(), 0.0});
    const auto l = cam.project({c.x() + side.x(), c.y() + side.y(), p.height_m / 2});
    const auto r = cam.project({c.x() - side.x(), c.y() - side.y(), p.height_m / 2});
    if (!head || !foot || !l || !r) continue;
    const int x0 = int(std::lround(l->x())), x1 = int(std::lround(r->x()));
    const int y0 = int(std::lround(head->y())), y1 = int(std::lround(foot->y()));
    const int ym = y0 + int(0.5 * (y1 - y0));
    cv::ellipse(img, cv::Point((x0 + x1) / 2, y0 + (ym - y0) / 8), cv::Size(std::max(1, (x1 - x0) / 5), std::max(1, (ym - y0) / 8)), 0, 0, 360,
                cv::Scalar(120, 150, 200), cv::FILLED);
    cv::rectangle(img, cv::Point(x0, y0 + (ym - y0) / 4), cv::Point(x1, ym), p.shirt_bgr, cv::FILLED);
    cv::rectangle(img, cv::Point(x0 + (x1 - x0) / 6, ym), cv::Point(x1 - (x1 - x0) / 6, y1), p.trousers_bgr, cv::FILLED);
  }
  return img;
}

Log make_log(const SceneOptions& o) {
  Log log;
  log.info.format = "sim";
  log.info.name = "synthetic";
  CameraModel cam(CameraModel::from_fov(o.image_w, o.image_h, 70.0 * M_PI / 180.0), CameraMount{});
  if (o.images) log.camera = cam;
  const double half_fov = cam.horizontal_fov_rad() / 2;
  for (int f = 0; f < o.scans; ++f) {
    const double t = f * o.dt_s;
    TruthFrame tr;
    tr.stamp_s = t;
    LaserScan s = render_scan(o, t, &tr.beam_owner, derive_seed(o.seed, std::uint64_t(f), 1));
    for (const auto& p : o.people) {
      PersonState st;
      st.id = p.id;
      const Eigen::Vector2d c = position_at(p, t);
      st.x_m = c.x();
      st.y_m = c.y();
      st.vx_mps = p.vel_mps.x();
      st.vy_mps = p.vel_mps.y();
      st.visible_fraction = 1;
      if (p.id == 0) tr.target = st;
      else {
        tr.others.push_back(st);
        const double bearing = std::atan2(c.y(), c.x());
        if (c.x() > 0 && (std::abs(bearing) < half_fov || c.norm() < o.range_max_m)) tr.other_in_view = true;
      }
    }
    log.scans.push_back(std::move(s));
    log.truth.push_back(tr);
    OdometrySample od;
    od.stamp_s = t;
    log.odometry.push_back(od);
    log.scan_odometry.push_back(Pose2());
    if (o.images) {
      CameraFrame cf;
      cf.stamp_s = t;
      cf.encoding = "bgr8";
      const cv::Mat img = render_image(o, cam, t, derive_seed(o.seed, std::uint64_t(f), 2));
      cf.width_px = img.cols;
      cf.height_px = img.rows;
      cf.data.assign(img.data, img.data + img.total() * img.elemSize());
      log.frames.push_back(std::move(cf));
    }
  }
  return log;
}

}  // namespace tagalong::synth
