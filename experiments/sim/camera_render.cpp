#include "experiments/sim/camera_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct View {
  double cx_w, cy_w, fx, fy, rx, ry, zc;  // camera position, forward and right axes, height
  double depth(double x, double y) const { return (x - cx_w) * fx + (y - cy_w) * fy; }
  double lateral(double x, double y) const { return (x - cx_w) * rx + (y - cy_w) * ry; }
};

View view_of(const Pose2& robot, const CameraModel& cam) {
  const CameraMount& m = cam.mount();
  const Pose2 c = robot * Pose2(m.x_m, m.y_m, m.yaw_rad);
  // Camera x (right) is base -y: right = (sin, -cos) of the heading.
  return {c.x_m, c.y_m, std::cos(c.theta_rad), std::sin(c.theta_rad), std::sin(c.theta_rad),
          -std::cos(c.theta_rad), m.z_m};
}

inline std::uint8_t sat8(double v) { return std::uint8_t(std::clamp(v, 0.0, 255.0)); }
inline std::uint8_t sat8f(float v) { return std::uint8_t(std::min(v, 255.0f)); }  // v >= 0 here

constexpr int kLut = 1024;
constexpr double kLampPeriod_m = 3.0;
inline int lut_index(double x_m, double phase_m) {
  return int((x_m + phase_m) * (kLut / kLampPeriod_m) + kLut * 1e5) & (kLut - 1);
}
}  // namespace

CameraModel camera_model(const CameraSpec& s) {
  CameraMount m;
  m.x_m = s.x_m;
  m.y_m = s.y_m;
  m.z_m = s.z_m;
  m.yaw_rad = s.yaw_rad;
  m.pitch_rad = s.pitch_rad;
  m.roll_rad = s.roll_rad;
  return CameraModel(CameraModel::from_fov(s.width_px, s.height_px, s.hfov_rad), m);
}

CameraRenderer::CameraRenderer(const World& world, const GridRayCaster& grid, const CameraModel& cam,
                               double lighting_variation, std::uint64_t seed)
    : world_(world), grid_(grid), cam_(cam), view_cam_(cam), lighting_(lighting_variation) {
  setup_tilt();
  cv::RNG rng(seed);
  lamp_phase_ = rng.uniform(0.0, 3.0);
  noise_.create(256, 256, CV_32F);
  rng.fill(noise_, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(noise_, noise_, cv::Size(0, 0), 2.0, 2.0, cv::BORDER_REFLECT);
  cv::Mat fine(256, 256, CV_32F);
  rng.fill(fine, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Scalar mean, sd;
  cv::meanStdDev(noise_, mean, sd);
  noise_ = 1.0 + 0.08 * (noise_ - mean[0]) / std::max(sd[0], 1e-9) + 0.03 * fine;
  // Bytes (64 kB stay in cache) through a 256-entry table back to 0.7..1.3.
  noise_.convertTo(noise8_, CV_8U, 255.0 / 0.6, -0.7 * 255.0 / 0.6);
  for (int i = 0; i < 256; ++i) noise_lut_[i] = float(0.7 + 0.6 * i / 255.0);
  light_x_.resize(kLut);
  light_y_.resize(kLut);
  lamp_.resize(kLut);
  for (int i = 0; i < kLut; ++i) {
    const double x = kLampPeriod_m * i / kLut;  // position within a lamp period
    const double c = 0.5 * (1 - std::cos(2 * M_PI * x / kLampPeriod_m));
    light_x_[i] = float(0.7 * c);
    light_y_[i] = float(0.3 * c);
    lamp_[i] = float(0.3 * std::exp(-std::pow(x - 1.5, 2) * 20));  // the lamp itself, on the ceiling
  }
}

void CameraRenderer::setup_tilt() {
  const CameraMount& m = cam_.mount();
  if (m.pitch_rad == 0 && m.roll_rad == 0) return;
  // Rotating a camera about its optical centre maps its picture by the
  // homography K R K^-1, exactly. So a tilted camera renders through a level
  // one (same centre, same yaw, same focal length; large enough to hold
  // every ray the tilted one sees) whose picture is then warped.
  tilted_ = true;
  CameraMount lm = m;
  lm.pitch_rad = lm.roll_rad = 0;
  const CameraIntrinsics& kr = cam_.intrinsics();
  const CameraModel level_probe(kr, lm);
  const Eigen::Vector3d t(m.x_m, m.y_m, m.z_m);
  Eigen::Matrix3d Rt_real, Rt_level;  // base axes in camera coordinates (R^T)
  for (int i = 0; i < 3; ++i) {
    Rt_real.col(i) = cam_.base_to_camera(t + Eigen::Vector3d::Unit(i));
    Rt_level.col(i) = level_probe.base_to_camera(t + Eigen::Vector3d::Unit(i));
  }
  const Eigen::Matrix3d level_to_real = Rt_real * Rt_level.transpose();  // ray in level coords -> real coords
  double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
  for (int c = 0; c < 4; ++c) {
    const double u = (c & 1) ? kr.width_px : 0, v = (c & 2) ? kr.height_px : 0;
    const Eigen::Vector3d ray_r((u - 0.5 - kr.cx_px) / kr.fx_px, (v - 0.5 - kr.cy_px) / kr.fy_px, 1.0);
    const Eigen::Vector3d ray_l = level_to_real.transpose() * ray_r;
    if (ray_l.z() < 0.1) throw RuntimeError("camera tilted too far to render through a level camera");
    umin = std::min(umin, kr.fx_px * ray_l.x() / ray_l.z());
    umax = std::max(umax, kr.fx_px * ray_l.x() / ray_l.z());
    vmin = std::min(vmin, kr.fy_px * ray_l.y() / ray_l.z());
    vmax = std::max(vmax, kr.fy_px * ray_l.y() / ray_l.z());
  }
  CameraIntrinsics kv = kr;
  kv.width_px = std::min(4096, int(std::ceil(umax - umin)) + 4);
  kv.height_px = std::min(4096, int(std::ceil(vmax - vmin)) + 4);
  kv.cx_px = -umin + 2;
  kv.cy_px = -vmin + 2;
  view_cam_ = CameraModel(kv, lm);
  Eigen::Matrix3d Kr, Kv;
  Kr << kr.fx_px, 0, kr.cx_px, 0, kr.fy_px, kr.cy_px, 0, 0, 1;
  Kv << kv.fx_px, 0, kv.cx_px, 0, kv.fy_px, kv.cy_px, 0, 0, 1;
  const Eigen::Matrix3d Hm = Kr * level_to_real * Kv.inverse();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) level_to_real_(r, c) = Hm(r, c);
}

cv::Rect2d CameraRenderer::to_real(const cv::Rect2d& r) const {
  if (!tilted_) return r;
  const std::vector<cv::Point2d> in{{r.x, r.y}, {r.x + r.width, r.y}, {r.x, r.y + r.height},
                                    {r.x + r.width, r.y + r.height}};
  std::vector<cv::Point2d> out;
  cv::perspectiveTransform(in, out, level_to_real_);
  double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18;
  for (const auto& p : out) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  return {x0, y0, x1 - x0, y1 - y0};
}

float CameraRenderer::light(double x, double y) const {
  // Ceiling lamps every 3 m along x (and y, for maps that are not corridors);
  // tabulated, as it is looked up for every floor pixel.
  return 1.0f - float(lighting_) * (light_x_[lut_index(x, lamp_phase_)] + light_y_[lut_index(y, lamp_phase_)]);
}

float CameraRenderer::lamp(double x) const { return lamp_[lut_index(x, lamp_phase_)]; }

void CameraRenderer::columns(const Pose2& robot, std::vector<Column>& cols) const {
  // boxes() and render() of one frame share the walls: cast once per pose.
  if (cache_valid_ && cache_pose_.x_m == robot.x_m && cache_pose_.y_m == robot.y_m &&
      cache_pose_.theta_rad == robot.theta_rad) {
    cols = cache_;
    return;
  }
  columns_uncached(robot, cols, view_cam_.intrinsics());
  cache_ = cols;
  cache_pose_ = robot;
  cache_valid_ = true;
}

void CameraRenderer::columns_uncached(const Pose2& robot, std::vector<Column>& cols,
                                      const CameraIntrinsics& k) const {
  const View v = view_of(robot, view_cam_);
  cols.resize(k.width_px);
  for (int u = 0; u < k.width_px; ++u) {
    const double xn = (u - k.cx_px) / k.fx_px;
    double dx = v.fx + xn * v.rx, dy = v.fy + xn * v.ry;
    const double n = std::hypot(dx, dy);
    dx /= n;
    dy /= n;
    const GridHit h = grid_.cast(v.cx_w, v.cy_w, dx, dy, 60.0);
    Column& c = cols[u];
    if (!h.hit) {
      c = {kInf, 0, 0, false};
      continue;
    }
    const double hx = v.cx_w + h.t_m * dx, hy = v.cy_w + h.t_m * dy;
    c.depth_m = std::max(h.t_m / n, 1e-3);  // horizontal distance -> depth along the optical axis
    c.x_face = h.x_face;
    c.tex_u_m = h.x_face ? hy : hx;
    c.hit_x_m = hx;
  }
}

std::vector<Billboard> CameraRenderer::figures(const Pose2& robot, const std::vector<PersonPose>& people,
                                               const std::vector<FigureStyle>& styles, double t_s) const {
  const CameraIntrinsics& k = view_cam_.intrinsics();
  const View v = view_of(robot, view_cam_);
  std::vector<Billboard> out;
  auto add = [&](double x, double y, double width, double z0, double z1, Rgb col, bool ell, int owner, int part,
                 double depth_bias) {
    const double d = v.depth(x, y) - depth_bias;
    if (d < 0.15) return;
    const double uc = k.cx_px + k.fx_px * v.lateral(x, y) / d;
    const double hw = 0.5 * k.fx_px * width / d;
    Billboard b{d, uc - hw, uc + hw, k.cy_px + k.fy_px * (v.zc - z1) / d, k.cy_px + k.fy_px * (v.zc - z0) / d,
                col, ell, owner, part};
    if (b.u1 < 0 || b.u0 > k.width_px || b.v1 < 0 || b.v0 > k.height_px) return;
    out.push_back(b);
  };
  for (std::size_t i = 0; i < people.size(); ++i) {
    const PersonPose& p = people[i];
    if (!p.exists) continue;
    const FigureStyle& st = styles[i];
    const double H = st.height_m;
    if (st.cutout && !st.cutout->bgra.empty()) {
      // A real person: one upright picture, feet on the floor, as wide as its aspect says.
      const double aspect = double(st.cutout->bgra.cols) / st.cutout->bgra.rows;
      const std::size_t before = out.size();
      add(p.pos_m.x(), p.pos_m.y(), aspect * H, 0.0, H, st.clothes.shirt, false, int(i), 4, 0);
      if (out.size() > before) out.back().cut = st.cutout.get();
      continue;
    }
    const Clothes& c = st.clothes;
    // Proportions of an adult: legs to 47 %, torso to 82 %, head above.
    for (const auto& leg : p.legs_m) add(leg.x(), leg.y(), 0.13, 0.0, 0.47 * H, c.trousers, false, int(i), 0, 0);
    add(p.pos_m.x(), p.pos_m.y(), 0.26 * H, 0.45 * H, 0.82 * H, c.shirt, false, int(i), 1, 0);
    add(p.pos_m.x(), p.pos_m.y(), 0.085 * H, 0.80 * H, 0.87 * H, c.skin, false, int(i), 2, 0);  // neck
    add(p.pos_m.x(), p.pos_m.y(), 0.095 * H, 0.86 * H, H, c.skin, true, int(i), 2, 0.0001);
    add(p.pos_m.x(), p.pos_m.y(), 0.10 * H, 0.95 * H, H, c.hair, true, int(i), 2, 0.0002);
  }
  for (const Obstacle& o : world_.obstacles) {
    if (!o.present(t_s)) continue;
    if (o.shape == Obstacle::Shape::Cylinder) {
      const std::size_t before = out.size();
      add(o.x_m, o.y_m, 2 * o.radius_m, 0, o.height_m, o.colour, false, -1, 3, o.radius_m);
      if (out.size() > before) out.back().texture = o.texture.get();
      continue;
    }
    // A box shows its footprint's extent across the view, at its front depth.
    const double cs = std::cos(o.yaw_rad), sn = std::sin(o.yaw_rad);
    double umin = kInf, umax = -kInf, dmin = kInf;
    for (int q = 0; q < 4; ++q) {
      const double ax = (q & 1 ? 0.5 : -0.5) * o.size_x_m, ay = (q & 2 ? 0.5 : -0.5) * o.size_y_m;
      const double x = o.x_m + cs * ax - sn * ay, y = o.y_m + sn * ax + cs * ay;
      const double d = v.depth(x, y);
      if (d < 0.15) continue;
      const double u = k.cx_px + k.fx_px * v.lateral(x, y) / d;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      dmin = std::min(dmin, d);
    }
    if (!(dmin < kInf)) continue;
    Billboard b{dmin, umin, umax, k.cy_px + k.fy_px * (v.zc - o.height_m) / dmin, k.cy_px + k.fy_px * v.zc / dmin,
                o.colour, false, -1, 3};
    b.texture = o.texture.get();
    if (b.u1 < 0 || b.u0 > k.width_px || b.v1 < 0 || b.v0 > k.height_px) continue;
    out.push_back(b);
  }
  // Painter's order: far first.
  std::stable_sort(out.begin(), out.end(), [](const Billboard& a, const Billboard& b) { return a.depth_m > b.depth_m; });
  return out;
}

namespace {
// Alpha (0..255) of a cut-out billboard at pixel (u, v), nearest sample.
inline int cut_alpha(const Billboard& b, int u, int v) {
  const cv::Mat& m = b.cut->bgra;
  const int x = std::clamp(int((u + 0.5 - b.u0) / (b.u1 - b.u0) * m.cols), 0, m.cols - 1);
  const int y = std::clamp(int((v + 0.5 - b.v0) / (b.v1 - b.v0) * m.rows), 0, m.rows - 1);
  return m.ptr<cv::Vec4b>(y)[x][3];
}

// Calls f(u, v) for every pixel of the billboard inside the image.
template <typename F>
void raster(const Billboard& b, int W, int H, F&& f) {
  const int u0 = std::max(0, int(std::ceil(b.u0 - 0.5))), u1 = std::min(W - 1, int(std::floor(b.u1 - 0.5)));
  const int v0 = std::max(0, int(std::ceil(b.v0 - 0.5))), v1 = std::min(H - 1, int(std::floor(b.v1 - 0.5)));
  const double uc = 0.5 * (b.u0 + b.u1), vc = 0.5 * (b.v0 + b.v1);
  const double au = std::max(0.5 * (b.u1 - b.u0), 1e-9), av = std::max(0.5 * (b.v1 - b.v0), 1e-9);
  for (int v = v0; v <= v1; ++v) {
    int a = u0, z = u1;
    if (b.ellipse) {
      const double dv = (v + 0.5 - vc) / av;
      if (dv * dv >= 1) continue;
      const double half = au * std::sqrt(1 - dv * dv);
      a = std::max(a, int(std::ceil(uc - half - 0.5)));
      z = std::min(z, int(std::floor(uc + half - 0.5)));
    }
    for (int u = a; u <= z; ++u) f(u, v);
  }
}
}  // namespace

namespace {
// Draws a cut-out person (billboard part 4) with lighting `shade`, clipped
// per column by the wall depth `wall_depth(u)`.
template <typename WallDepth>
void draw_cutout(const Billboard& b, float shade, WallDepth&& wall_depth, cv::Mat& img) {
  const int W = img.cols, H = img.rows;
  // Shrink the picture to about the figure's size first (area averaging, no
  // aliasing), then sample it bilinearly per pixel; enlarge by sampling only.
  const cv::Mat& src0 = b.cut->bgra;
  const double bw = b.u1 - b.u0, bh = b.v1 - b.v0;
  thread_local cv::Mat small;
  const cv::Mat* src = &src0;
  if (bh < src0.rows) {
    cv::resize(src0, small, cv::Size(std::max(1, int(std::lround(bw))), std::max(1, int(std::lround(bh)))), 0, 0,
               cv::INTER_AREA);
    src = &small;
  }
  const double sx = src->cols / bw, sy = src->rows / bh;
  const int u0 = std::max(0, int(std::ceil(b.u0 - 0.5))), u1 = std::min(W - 1, int(std::floor(b.u1 - 0.5)));
  const int v0 = std::max(0, int(std::ceil(b.v0 - 0.5))), v1 = std::min(H - 1, int(std::floor(b.v1 - 0.5)));
  const int cw = src->cols, ch = src->rows;
  for (int v = v0; v <= v1; ++v) {
    const double y = std::clamp((v + 0.5 - b.v0) * sy - 0.5, 0.0, ch - 1.0);
    const int y0 = int(y), y1 = std::min(y0 + 1, ch - 1);
    const float fy = float(y - y0);
    const cv::Vec4b* r0 = src->ptr<cv::Vec4b>(y0);
    const cv::Vec4b* r1 = src->ptr<cv::Vec4b>(y1);
    cv::Vec3b* out = img.ptr<cv::Vec3b>(v);
    for (int u = u0; u <= u1; ++u) {
      if (b.depth_m >= wall_depth(u)) continue;  // behind the wall in this column
      const double x = std::clamp((u + 0.5 - b.u0) * sx - 0.5, 0.0, cw - 1.0);
      const int x0 = int(x), x1 = std::min(x0 + 1, cw - 1);
      const float fx = float(x - x0);
      float px[4];
      for (int c = 0; c < 4; ++c)
        px[c] = (1 - fy) * ((1 - fx) * r0[x0][c] + fx * r0[x1][c]) + fy * ((1 - fx) * r1[x0][c] + fx * r1[x1][c]);
      const float a = px[3] * (1.0f / 255.0f);
      if (a <= 0.004f) continue;
      // Blend at the mask edge: the soft alpha mixes the person into what is behind.
      for (int c = 0; c < 3; ++c) out[u][c] = sat8f(a * std::min(px[c] * shade, 255.0f) + (1 - a) * out[u][c]);
    }
  }
}
}  // namespace

void CameraRenderer::boxes(const Pose2& robot, const std::vector<Billboard>& figs, std::size_t n_people,
                           std::vector<PersonState*>& states) const {
  const int W = view_cam_.intrinsics().width_px, H = view_cam_.intrinsics().height_px;
  thread_local std::vector<Column> cols;
  columns(robot, cols);
  thread_local cv::Mat ids;
  ids.create(H, W, CV_16S);
  ids.setTo(-1);
  std::vector<double> total(n_people, 0), visible(n_people, 0);
  std::vector<cv::Rect2d> box(n_people);
  std::vector<bool> any(n_people, false);
  for (const Billboard& b : figs) {
    const short id = short(b.owner >= 0 ? b.owner : -2);
    raster(b, W, H, [&](int u, int v) {
      if (b.depth_m < cols[u].depth_m && (!b.cut || cut_alpha(b, u, v) >= 128)) ids.at<short>(v, u) = id;
    });
    if (b.owner < 0) continue;
    const int o = b.owner;
    const cv::Rect2d r(b.u0, b.v0, b.u1 - b.u0, b.v1 - b.v0);
    box[o] = any[o] ? (box[o] | r) : r;
    any[o] = true;
  }
  // Each person's own pixels, as if nothing else were there (its parts overlap).
  for (std::size_t p = 0; p < n_people; ++p) {
    if (!any[p]) continue;
    const cv::Rect clip = cv::Rect(cv::Point(int(std::floor(box[p].x)), int(std::floor(box[p].y))),
                                   cv::Point(int(std::ceil(box[p].x + box[p].width)) + 1,
                                             int(std::ceil(box[p].y + box[p].height)) + 1)) &
                          cv::Rect(0, 0, W, H);
    if (clip.empty()) continue;
    cv::Mat own = cv::Mat::zeros(clip.size(), CV_8U);
    for (const Billboard& b : figs)
      if (b.owner == int(p)) raster(b, W, H, [&](int u, int v) {
          if (clip.contains({u, v}) && (!b.cut || cut_alpha(b, u, v) >= 128))
            own.at<std::uint8_t>(v - clip.y, u - clip.x) = 1;
        });
    total[p] = cv::countNonZero(own);
    visible[p] = cv::countNonZero(ids(clip) == short(p));
  }
  for (std::size_t p = 0; p < n_people && p < states.size(); ++p) {
    PersonState* s = states[p];
    if (!s) continue;
    s->box_x_px = s->box_y_px = s->box_w_px = s->box_h_px = 0;
    s->visible_fraction = 0;
    if (!any[p] || total[p] <= 0 || visible[p] <= 0) continue;
    const cv::Rect2d r = to_real(box[p]) & cv::Rect2d(0, 0, cam_.intrinsics().width_px, cam_.intrinsics().height_px);
    if (r.width <= 0 || r.height <= 0) continue;
    s->box_x_px = float(r.x);
    s->box_y_px = float(r.y);
    s->box_w_px = float(r.width);
    s->box_h_px = float(r.height);
    s->visible_fraction = float(visible[p] / total[p]);
  }
}

cv::Mat CameraRenderer::render(const Pose2& robot, const std::vector<Billboard>& figs,
                               const std::vector<PersonPose>&, const std::vector<FigureStyle>&, double) const {
  cv::Mat img;
  render_into(robot, figs, img);
  return img;
}

void CameraRenderer::render_into(const Pose2& robot, const std::vector<Billboard>& figs, cv::Mat& out) const {
  // A tilted camera: the level picture, then the homography of the rotation.
  thread_local cv::Mat level;
  cv::Mat& img = tilted_ ? level : out;
  render_level(robot, figs, img);
  if (tilted_)
    cv::warpPerspective(level, out, level_to_real_, cv::Size(cam_.intrinsics().width_px, cam_.intrinsics().height_px),
                        cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

void CameraRenderer::render_level(const Pose2& robot, const std::vector<Billboard>& figs, cv::Mat& img) const {
  const CameraIntrinsics& k = view_cam_.intrinsics();
  const int W = k.width_px, H = k.height_px;
  const View view = view_of(robot, view_cam_);
  thread_local std::vector<Column> cols;
  columns(robot, cols);
  // Floor, walls and ceiling are smooth: rendered at half resolution and
  // scaled up (bilinear), which halves the frame time; figures are drawn
  // at full resolution on top, clipped by the full-resolution wall depth.
  CameraIntrinsics kh = k;
  kh.width_px = (W + 1) / 2;
  kh.height_px = (H + 1) / 2;
  kh.fx_px = 0.5 * k.fx_px;
  kh.fy_px = 0.5 * k.fy_px;
  kh.cx_px = 0.5 * (k.cx_px + 0.5) - 0.5;
  kh.cy_px = 0.5 * (k.cy_px + 0.5) - 0.5;
  // Half-resolution column i is centred on full-resolution columns 2i and
  // 2i + 1: it takes the wall of column 2i (a quarter of a half-resolution
  // pixel off, invisible in the smooth background) instead of casting again.
  thread_local std::vector<Column> half_cols;
  half_cols.resize(kh.width_px);
  for (int i = 0; i < kh.width_px; ++i) half_cols[i] = cols[std::min(2 * i, W - 1)];
  thread_local cv::Mat bg;
  bg.create(kh.height_px, kh.width_px, CV_8UC3);
  auto background = [&](const CameraIntrinsics& k, int W, int H, const std::vector<Column>& cols, cv::Mat& img) {
  const Rgb wc = world_.wall_colour, fc = world_.floor_colour;
  const bool metal = world_.wall_material == "metal";
  const double Hw = world_.wall_height_m;
  // Per column: the wall's shade, texture column and seam (metal panels).
  thread_local std::vector<float> xn, col_shade;
  thread_local std::vector<int> col_tu;
  xn.resize(W);
  col_shade.resize(W);
  col_tu.resize(W);
  for (int u = 0; u < W; ++u) {
    xn[u] = float((u - k.cx_px) / k.fx_px);
    const Column& c = cols[u];
    if (!(c.depth_m < kInf)) continue;
    const bool seam = metal && std::fmod(c.tex_u_m + 1200.0, 1.2) < 0.02;
    col_shade[u] = float((c.x_face ? 0.85 : 1.0) * light(c.hit_x_m, 0) * (seam ? 0.6 : 1.0) / (1 + 0.03 * c.depth_m));
    col_tu[u] = int(c.tex_u_m * 80.0 + 8e6) & 255;
  }
  const std::uint8_t* noise8 = noise8_.ptr<std::uint8_t>(0);
  const float* nl = noise_lut_;
  for (int v = 0; v < H; ++v) {
    auto* row = img.ptr<cv::Vec3b>(v);
    const double dy = (v - k.cy_px) / k.fy_px;  // > 0 below the horizon
    const double floor_depth = dy > 1e-9 ? view.zc / dy : kInf;
    const double ceil_depth = dy < -1e-9 ? (Hw - view.zc) / -dy : kInf;
    const double plane = std::min(floor_depth, ceil_depth);
    const bool is_floor = floor_depth < ceil_depth;
    // Floor/ceiling point of this row: p = a + xn * b (linear along the row).
    const float ax = float(view.cx_w + plane * view.fx), bx = float(plane * view.rx);
    const float ay = float(view.cy_w + plane * view.fy), by = float(plane * view.ry);
    const float atten = float(1.0 / (1 + (is_floor ? 0.05 : 0.03) * plane));
    for (int u = 0; u < W; ++u) {
      const Column& c = cols[u];
      if (c.depth_m < plane) {
        // Wall: texture by position along the face and height.
        const double z = view.zc - dy * c.depth_m;
        float g = nl[noise8[((int(z * 80.0 + 8e6) & 255) << 8) | col_tu[u]]];
        if (metal) g *= 0.95f + 0.05f * float((int(z * 40.0 + 8e6) & 7) < 4);
        else if (int(z * 100.0 + 6e6) % 60 == 0) g *= 0.8f;  // concrete courses every 0.6 m
        if (z < 0.1) g *= 0.55f;                           // skirting board
        const float sh = col_shade[u] * g;
        row[u] = cv::Vec3b(sat8f(wc.b * sh), sat8f(wc.g * sh), sat8f(wc.r * sh));
        continue;
      }
      const float x = ax + xn[u] * bx, y = ay + xn[u] * by;
      if (is_floor) {
        // Vinyl tiles of 0.4 m in two tones with grout lines.
        const float tx = x * 2.5f + 1e5f, ty = y * 2.5f + 1e5f;
        const int ix = int(tx), iy = int(ty);
        float g = ((ix + iy) & 1) ? 1.0f : 0.9f;
        if (tx - float(ix) < 0.025f || ty - float(iy) < 0.025f) g *= 0.75f;
        g *= nl[noise8[((int(y * 60.0f + 6e5f) & 255) << 8) | (int(x * 60.0f + 6e5f) & 255)]];
        const float sh = light(x, y) * g * atten;
        row[u] = cv::Vec3b(sat8f(fc.b * sh), sat8f(fc.g * sh), sat8f(fc.r * sh));
      } else {
        const float sh = std::min(1.25f, light(x, y) * 1.1f + lamp(x)) * atten;
        row[u] = cv::Vec3b(sat8f(215 * sh), sat8f(215 * sh), sat8f(209 * sh));
      }
    }
  }
  };
  background(kh, kh.width_px, kh.height_px, half_cols, bg);
  cv::resize(bg, img, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
  for (const Billboard& b : figs) {
    if (b.cut) {
      const double lx = view.cx_w + b.depth_m * view.fx, ly = view.cy_w + b.depth_m * view.fy;
      // Crops are a little darker than the lit corridor: 1.15 brings them level.
      const float shade = float(1.15 * light(lx, ly) / (1 + 0.03 * b.depth_m));
      draw_cutout(b, shade, [&](int u) { return cols[u].depth_m; }, img);
      continue;
    }
    if (b.texture) {
      // An obstacle wearing a picture (the target's colours): lit like a
      // cut-out person, so that the same cloth renders to the same colours.
      const double lx = view.cx_w + b.depth_m * view.fx, ly = view.cy_w + b.depth_m * view.fy;
      const float shade = float(1.15 * light(lx, ly) / (1 + 0.03 * b.depth_m));
      const cv::Mat& t = *b.texture;
      const double sx = t.cols / std::max(b.u1 - b.u0, 1e-9), sy = t.rows / std::max(b.v1 - b.v0, 1e-9);
      raster(b, W, H, [&](int u, int v) {
        if (b.depth_m >= cols[u].depth_m) return;
        const int x = std::clamp(int((u + 0.5 - b.u0) * sx), 0, t.cols - 1);
        const int y = std::clamp(int((v + 0.5 - b.v0) * sy), 0, t.rows - 1);
        const cv::Vec3b p = t.at<cv::Vec3b>(y, x);
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(sat8f(p[0] * shade), sat8f(p[1] * shade), sat8f(p[2] * shade));
      });
      continue;
    }
    const double uc = 0.5 * (b.u0 + b.u1), hw = std::max(0.5 * (b.u1 - b.u0), 1e-9);
    const double vh = std::max(b.v1 - b.v0, 1e-9);
    // Lighting at the figure; cylinder-like shading across it; cloth texture.
    const double lx = view.cx_w + b.depth_m * view.fx, ly = view.cy_w + b.depth_m * view.fy;
    const double base = light(lx, ly) / (1 + 0.03 * b.depth_m);
    const double scale = 256.0 / std::max(hw * 2, 8.0);
    raster(b, W, H, [&](int u, int v) {
      if (b.depth_m >= cols[u].depth_m) return;
      const double e = (u + 0.5 - uc) / hw;
      double s = base * (1.0 - 0.35 * e * e);
      if (b.part == 1) s *= 1.05 - 0.15 * (v - b.v0) / vh;  // light from above
      if (b.part == 3) s *= 0.95 + 0.1 * (v - b.v0) / vh;
      s *= noise_lut_[noise8_.at<std::uint8_t>(int((v - b.v0) * scale) & 255, int((u - b.u0) * scale) & 255)];
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(sat8(b.colour.b * s), sat8(b.colour.g * s), sat8(b.colour.r * s));
    });
  }
}


CameraFrame encode_frame(const cv::Mat& bgr, double stamp_s, int quality) {
  CameraFrame f;
  f.stamp_s = stamp_s;
  f.encoding = "jpeg";
  f.width_px = bgr.cols;
  f.height_px = bgr.rows;
  std::vector<uchar> buf;
  cv::imencode(".jpg", bgr, buf, {cv::IMWRITE_JPEG_QUALITY, quality});
  f.data.assign(buf.begin(), buf.end());
  return f;
}

}  // namespace tagalong::sim
