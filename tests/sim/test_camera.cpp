#include <cmath>

#include <doctest/doctest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/sim/camera_render.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
struct Scene {
  World world;
  std::unique_ptr<GridRayCaster> grid;
  CameraModel cam;
  Scene() {
    world.grid = OccupancyGrid(400, 400, 0.05, Cell::Free);  // open floor, no walls
    world.grid.origin_m = {-10, -10};
    grid = std::make_unique<GridRayCaster>(world.grid);
    CameraSpec spec;  // 640x480, 70 deg, 0.8 m high, 5 cm ahead of the base
    cam = camera_model(spec);
  }
};

PersonPose standing(double x, double y) {
  PersonMotion m(PersonMotion::keys_from_waypoints({{x, y, 1, 0}}, 0), false);
  return m.at(0);
}

FigureStyle style(Rgb shirt) {
  FigureStyle s;
  s.clothes.shirt = shirt;
  s.clothes.trousers = {20, 20, 200};
  s.height_m = 1.7;
  return s;
}

// Bounding box of the pixels that differ between two pictures.
cv::Rect changed(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Mat g;
  cv::transform(d, g, cv::Matx13f(1, 1, 1));
  std::vector<cv::Point> pts;
  cv::findNonZero(g > 30, pts);
  return pts.empty() ? cv::Rect() : cv::boundingRect(pts);
}
}  // namespace

TEST_CASE("a 3-D point projects to its pixel in the rendered picture and back") {
  Scene s;
  CameraRenderer r(s.world, *s.grid, s.cam, 0.0, 1);
  // A red bin at (4, 0.7) in the world; the robot at the origin facing +x.
  s.world.obstacles.push_back({Obstacle::Shape::Cylinder, 4.0, 0.7, 0, 0, 0, 0.15, 1.0, {230, 20, 20}});
  const Pose2 robot(0, 0, 0);
  const auto figs = r.figures(robot, {}, {}, 0.0);
  REQUIRE(figs.size() == 1);
  const cv::Mat img = r.render(robot, figs, {}, {}, 0.0);
  const auto uv = s.cam.project({4.0 - 0.15, 0.7, 0.5});  // front of the bin, half height
  REQUIRE(uv);
  const cv::Vec3b px = img.at<cv::Vec3b>(int(std::lround(uv->y())), int(std::lround(uv->x())));
  CHECK(px[2] > 120);  // red dominates
  CHECK(px[1] < 60);
  CHECK(px[0] < 60);
  // The bin's foot pixel back-projects onto the floor where the bin stands.
  const auto foot = s.cam.project({4.0 - 0.15, 0.7, 0.0});
  const auto back = s.cam.backproject_to_plane(*foot, 0.0);
  REQUIRE(back);
  CHECK(back->x() == doctest::Approx(3.85).epsilon(1e-9));
  CHECK(back->y() == doctest::Approx(0.7).epsilon(1e-9));
  // The robot turned by 30 deg sees the same world point at the pixel of the
  // point expressed in its new base frame.
  const Pose2 turned(0, 0, 30 * M_PI / 180);
  const cv::Mat img2 = r.render(turned, r.figures(turned, {}, {}, 0.0), {}, {}, 0.0);
  const Eigen::Vector2d rel = turned.inverse() * Eigen::Vector2d(3.85, 0.7);
  const auto uv2 = s.cam.project({rel.x(), rel.y(), 0.5});
  REQUIRE(uv2);
  const cv::Vec3b p2 = img2.at<cv::Vec3b>(int(std::lround(uv2->y())), int(std::lround(uv2->x())));
  CHECK(p2[2] > 120);
  CHECK(p2[1] < 60);
}

TEST_CASE("a figure's box matches its projected size and the rendered pixels") {
  Scene s;
  CameraRenderer r(s.world, *s.grid, s.cam, 0.0, 1);
  const Pose2 robot(0, 0, 0);
  for (double dist : {2.0, 3.5, 6.0}) {
    const std::vector<PersonPose> people{standing(dist, 0.3)};
    const std::vector<FigureStyle> styles{style({20, 200, 20})};
    const auto figs = r.figures(robot, people, styles, 0.0);
    PersonState st;
    std::vector<PersonState*> states{&st};
    r.boxes(robot, figs, 1, states);
    // Height in pixels = fy * H / depth (depth along the optical axis from the camera at x = 0.05).
    const double depth = dist - s.cam.mount().x_m;
    const double fy = s.cam.intrinsics().fy_px;
    CHECK(st.box_h_px == doctest::Approx(fy * 1.7 / depth).epsilon(0.01));
    // Top of the head at z = H, feet at z = 0.
    CHECK(st.box_y_px == doctest::Approx(s.cam.project({dist, 0.3, 1.7})->y()).epsilon(0.005));
    CHECK(st.visible_fraction == doctest::Approx(1.0));
    // The rendered figure covers the box.
    const cv::Mat empty = r.render(robot, {}, {}, {}, 0.0);
    const cv::Mat with = r.render(robot, figs, people, styles, 0.0);
    const cv::Rect px = changed(empty, with);
    CHECK(std::abs(px.x - st.box_x_px) <= 2.0);
    CHECK(std::abs(px.y - st.box_y_px) <= 2.0);
    CHECK(std::abs(px.width - st.box_w_px) <= 3.0);
    CHECK(std::abs(px.height - st.box_h_px) <= 3.0);
  }
}

TEST_CASE("the nearer person hides the farther one (painter's order)") {
  Scene s;
  CameraRenderer r(s.world, *s.grid, s.cam, 0.0, 1);
  const Pose2 robot(0, 0, 0);
  const std::vector<PersonPose> people{standing(5.0, 0.0), standing(2.5, 0.1)};
  const std::vector<FigureStyle> styles{style({20, 200, 20}), style({200, 20, 20})};
  const auto figs = r.figures(robot, people, styles, 0.0);
  PersonState far_st, near_st;
  std::vector<PersonState*> states{&far_st, &near_st};
  r.boxes(robot, figs, 2, states);
  CHECK(near_st.visible_fraction == doctest::Approx(1.0));
  CHECK(far_st.visible_fraction < 0.6);
  CHECK(far_st.visible_fraction > 0.0);
  const cv::Mat img = r.render(robot, figs, people, styles, 0.0);
  // The far person's torso centre is behind the near person's torso: red wins.
  const auto uv = s.cam.project({5.0, 0.0, 1.1});
  const cv::Vec3b px = img.at<cv::Vec3b>(int(uv->y()), int(uv->x()));
  CHECK(px[2] > px[1]);
  // A wall between hides a person entirely.
  World walled = s.world;
  for (int iy = 0; iy < 400; ++iy) walled.grid.at(280, iy) = Cell::Occupied;  // x = 4.0
  GridRayCaster g2(walled.grid);
  CameraRenderer r2(walled, g2, s.cam, 0.0, 1);
  PersonState hidden;
  std::vector<PersonState*> one{&hidden};
  const std::vector<PersonPose> behind{standing(5.0, 0.0)};
  r2.boxes(robot, r2.figures(robot, behind, {styles[0]}, 0.0), 1, one);
  CHECK(hidden.box_w_px == 0.0f);
  CHECK(hidden.visible_fraction == 0.0f);
}

TEST_CASE("a pitched and rolled camera renders a known 3-D point at its projected pixel") {
  Scene s;
  s.world.obstacles.push_back({Obstacle::Shape::Cylinder, 4.0, 0.7, 0, 0, 0, 0.15, 1.0, {230, 20, 20}});
  const Pose2 robot(0, 0, 0);
  for (const auto& [pitch_deg, roll_deg] : std::vector<std::pair<double, double>>{{12, 0}, {8, 6}, {-10, -4}}) {
    CameraSpec spec;
    spec.pitch_rad = pitch_deg * M_PI / 180;
    spec.roll_rad = roll_deg * M_PI / 180;
    const CameraModel cam = camera_model(spec);
    CameraRenderer r(s.world, *s.grid, cam, 0.0, 1);
    const cv::Mat img = r.render(robot, r.figures(robot, {}, {}, 0.0), {}, {}, 0.0);
    REQUIRE(img.cols == 640);
    REQUIRE(img.rows == 480);
    // The bin's front at three heights lands on red pixels of the tilted picture...
    for (double z : {0.2, 0.5, 0.8}) {
      const auto uv = cam.project({4.0 - 0.15, 0.7, z});
      REQUIRE(uv);
      const cv::Vec3b px = img.at<cv::Vec3b>(int(std::lround(uv->y())), int(std::lround(uv->x())));
      CHECK(px[2] > 120);
      CHECK(px[1] < 60);
    }
    // ...while the level camera would put it elsewhere (the tilt matters).
    const auto level = s.cam.project({3.85, 0.7, 0.5});
    const auto tilted = cam.project({3.85, 0.7, 0.5});
    CHECK(std::hypot(level->x() - tilted->x(), level->y() - tilted->y()) > 30);
    // The red pixels' centre is the projection of the bin's visible centre.
    cv::Mat red;
    cv::inRange(img, cv::Scalar(0, 0, 120), cv::Scalar(80, 80, 255), red);
    const cv::Moments mo = cv::moments(red, true);
    REQUIRE(mo.m00 > 100);
    const auto centre = cam.project({3.85, 0.7, 0.5});
    CHECK(std::abs(mo.m10 / mo.m00 - centre->x()) < 3.0);
    CHECK(std::abs(mo.m01 / mo.m00 - centre->y()) < 3.0);
    // The floor point below it back-projects through the tilted model.
    const auto foot = cam.project({3.85, 0.7, 0.0});
    const auto back = cam.backproject_to_plane(*foot, 0.0);
    REQUIRE(back);
    CHECK(back->x() == doctest::Approx(3.85).epsilon(1e-9));
  }
  // A person's truth box under pitch: top at the head, bottom at the feet.
  CameraSpec spec;
  spec.pitch_rad = 10 * M_PI / 180;
  const CameraModel cam = camera_model(spec);
  CameraRenderer r(s.world, *s.grid, cam, 0.0, 1);
  const std::vector<PersonPose> people{standing(3.0, 0.2)};
  PersonState st;
  std::vector<PersonState*> states{&st};
  r.boxes(robot, r.figures(robot, people, {style({20, 200, 20})}, 0.0), 1, states);
  CHECK(st.box_y_px == doctest::Approx(cam.project({3.0, 0.2, 1.7})->y()).epsilon(0.01));
  CHECK(st.box_y_px + st.box_h_px == doctest::Approx(cam.project({3.0, 0.2, 0.0})->y()).epsilon(0.01));
}
