// Real pedestrian appearance: grabCut cut-outs of INRIA crops drawn as
// upright figures. The cutting and drawing are tested on a synthetic crop
// (no data needed); the real crops where ../shared/data/inria/pos exists.
#include <cmath>
#include <fstream>

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "experiments/sim/appearance.hpp"
#include "experiments/sim/camera_render.hpp"
#include "experiments/sim/inria_cutout.hpp"
#include "experiments/sim/simulator.hpp"
#include "sim_test_util.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
// A 96x160 crop laid out like INRIA's: a person (red shirt, blue trousers,
// skin head) 96 px tall inside the 64x128 window at (16,16), over a
// textured grey-green background.
cv::Mat synthetic_crop() {
  cv::Mat img(160, 96, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(60, 110, 60), cv::Scalar(110, 160, 110));
  cv::ellipse(img, {48, 40}, {7, 9}, 0, 0, 360, cv::Scalar(130, 160, 205), cv::FILLED);  // head
  cv::rectangle(img, cv::Rect(36, 49, 24, 40), cv::Scalar(30, 30, 210), cv::FILLED);     // shirt
  cv::rectangle(img, cv::Rect(37, 89, 9, 55), cv::Scalar(160, 40, 30), cv::FILLED);      // legs
  cv::rectangle(img, cv::Rect(50, 89, 9, 55), cv::Scalar(160, 40, 30), cv::FILLED);
  return img;
}

struct OpenFloor {
  World world;
  std::unique_ptr<GridRayCaster> grid;
  CameraModel cam = camera_model(CameraSpec{});
  OpenFloor() {
    world.grid = OccupancyGrid(400, 400, 0.05, Cell::Free);
    world.grid.origin_m = {-10, -10};
    grid = std::make_unique<GridRayCaster>(world.grid);
  }
};

// A 2 s scenario in a 20 m corridor with the given people (YAML list items)
// and obstacles.
std::string scenario(const test::TempDir& dir, const std::string& people, const std::string& obstacles = "[]") {
  const std::string path = dir.file("s.yaml");
  std::ofstream(path) << "name: inria\nfamily: test\nduration_s: 2\n"
                         "world:\n  corridor: {length_m: 20, width_m: 2.0}\n  obstacles: "
                      << obstacles << "\npeople:\n" << people << "robot: {x_m: 0.5, y_m: 0.0}\n";
  return path;
}

PersonPose standing(double x, double y) {
  return PersonMotion(PersonMotion::keys_from_waypoints({{x, y, 1, 0}}, 0), false).at(0);
}
}  // namespace

TEST_CASE("grabCut cuts the person out of a crop with its known window") {
  const Cutout c = cut_out_person(synthetic_crop(), "synthetic");
  REQUIRE(!c.bgra.empty());
  CHECK(c.bgra.type() == CV_8UC4);
  // Tight around the drawn person: 24..26 px wide (shirt + soft edge), head top 31 to feet 143.
  CHECK(c.bgra.cols == doctest::Approx(24).epsilon(0.15));
  CHECK(c.bgra.rows == doctest::Approx(113).epsilon(0.05));
  CHECK(usable(c));
  // Measured clothes are the drawn ones (RGB).
  CHECK(std::abs(int(c.shirt.r) - 210) < 12);
  CHECK(int(c.shirt.b) < 50);
  CHECK(int(c.trousers.b) > 130);
  // The alpha edge is soft: values strictly between 0 and 255 exist.
  int soft = 0;
  for (int v = 0; v < c.bgra.rows; ++v)
    for (int u = 0; u < c.bgra.cols; ++u) {
      const int a = c.bgra.at<cv::Vec4b>(v, u)[3];
      soft += a > 10 && a < 245;
    }
  CHECK(soft > 50);
  // Background between the legs is cut away.
  CHECK(int(c.bgra.at<cv::Vec4b>(c.bgra.rows - 10, c.bgra.cols / 2)[3]) < 60);
  // Deterministic.
  const Cutout d = cut_out_person(synthetic_crop(), "synthetic");
  CHECK(cv::norm(c.bgra, d.bgra, cv::NORM_INF) == 0);
}

TEST_CASE("a cut-out figure stands on the floor at its projected size, blends at its edge, occludes") {
  OpenFloor f;
  CameraRenderer r(f.world, *f.grid, f.cam, 0.0, 1);
  auto cut = std::make_shared<const Cutout>(cut_out_person(synthetic_crop(), "synthetic"));
  FigureStyle st;
  st.height_m = 1.75;
  st.cutout = cut;
  const Pose2 robot(0, 0, 0);
  for (double dist : {2.0, 4.0, 7.0}) {
    const std::vector<PersonPose> people{standing(dist, 0.2)};
    const auto figs = r.figures(robot, people, {st}, 0.0);
    REQUIRE(figs.size() == 1);
    PersonState ps;
    std::vector<PersonState*> states{&ps};
    r.boxes(robot, figs, 1, states);
    const double depth = dist - f.cam.mount().x_m, fy = f.cam.intrinsics().fy_px;
    CHECK(ps.box_h_px == doctest::Approx(fy * 1.75 / depth).epsilon(0.01));
    CHECK(ps.box_w_px == doctest::Approx(fy * 1.75 / depth * cut->bgra.cols / cut->bgra.rows).epsilon(0.02));
    CHECK(ps.box_y_px + ps.box_h_px == doctest::Approx(f.cam.project({dist, 0.2, 0.0})->y()).epsilon(0.005));
    CHECK(ps.visible_fraction == doctest::Approx(1.0));
    const cv::Mat img = r.render(robot, figs, people, {st}, 0.0);
    // The shirt (red) is at 60 % of the height; the image there is red.
    const auto uv = f.cam.project({dist, 0.2, 0.62 * 1.75});
    const cv::Vec3b px = img.at<cv::Vec3b>(int(uv->y()), int(uv->x()));
    CHECK(px[2] > 150);
    CHECK(px[0] < 90);
    if (dist == 2.0) {
      // Blending: across the shirt's left edge the red channel rises through
      // intermediate values, not in one step from background to shirt.
      const cv::Mat empty = r.render(robot, {}, {}, {}, 0.0);
      const int v = int(uv->y());
      int mixed = 0;
      for (int u = int(ps.box_x_px) - 2; u < int(uv->x()); ++u) {
        const double bg = empty.at<cv::Vec3b>(v, u)[2], fg = px[2], got = img.at<cv::Vec3b>(v, u)[2];
        mixed += got > bg + 0.15 * (fg - bg) && got < fg - 0.15 * (fg - bg);
      }
      CHECK(mixed >= 1);
    }
  }
  // A procedural person in front hides part of the cut-out one.
  FigureStyle near;
  near.clothes.shirt = {20, 200, 20};
  const std::vector<PersonPose> two{standing(5.0, 0.2), standing(2.5, 0.15)};
  const auto figs = r.figures(robot, two, {st, near}, 0.0);
  PersonState a, b;
  std::vector<PersonState*> states{&a, &b};
  r.boxes(robot, figs, 2, states);
  CHECK(b.visible_fraction == doctest::Approx(1.0));
  CHECK(a.visible_fraction < 0.5);
}

TEST_CASE("appearance: inria without the crops falls back to procedural figures and says so") {
  test::TempDir tmp("inria");
  const std::string people =
      "  - {role: target, appearance: inria, clothes: {shirt: [200, 30, 30]},"
      " path: [{x_m: 2.0, y_m: 0.0}, {x_m: 6.0, y_m: 0.0, speed_mps: 0.35}]}\n"
      "  - {appearance: like_target, path: [{x_m: 3.0, y_m: -0.5}, {x_m: 7.0, y_m: -0.5, speed_mps: 0.35}]}\n";
  const Scenario s = load_scenario(scenario(tmp, people));
  SimOptions opt;
  opt.data_dir = tmp.file("no-such-data");
  const Log log = simulate(s, 1, opt);
  CHECK(log.frames.size() == 21);
  CHECK(log.info.attributes.at("appearance") == "procedural (inria crops absent);like_target");
  CHECK(log.info.attributes.at("target_shirt_rgb") == "200,30,30");
  // The look-alike wears the target's clothes (procedural here).
  std::vector<Obstacle> none;
  const Appearance look = choose_appearance(s, "", 1, none);
  CHECK(look.inria_missing);
  CHECK(look.styles[1].clothes.shirt.r == 200);
}

TEST_CASE("real INRIA crops: the target and its look-alike share a cut-out; same seed, same log") {
  const std::string data = REQUIRE_SHARED_DATA("inria/pos");
  test::TempDir tmp("inria");
  const std::string people =
      "  - {role: target, appearance: inria, clothes: {shirt: [200, 30, 30]},"
      " path: [{x_m: 2.0, y_m: 0.0}, {x_m: 6.0, y_m: 0.0, speed_mps: 0.35}]}\n"
      "  - {appearance: like_target, path: [{x_m: 3.0, y_m: -0.5}, {x_m: 7.0, y_m: -0.5, speed_mps: 0.35}]}\n"
      "  - {appearance: inria, path: [{x_m: 9.0, y_m: 0.5}, {x_m: 4.0, y_m: 0.5, speed_mps: 0.5}]}\n";
  const Scenario s = load_scenario(scenario(tmp, people, "[{x_m: 8, y_m: -0.7, colour: [200, 30, 30]}]"));
  SimOptions opt;
  opt.data_dir = test::shared_data();
  std::vector<Obstacle> obstacles = s.obstacles;
  const Appearance look = choose_appearance(s, data, 3, obstacles);
  REQUIRE(look.styles[0].cutout);
  CHECK(usable(*look.styles[0].cutout));
  CHECK(look.styles[1].cutout == look.styles[0].cutout);
  REQUIRE(look.styles[2].cutout);
  CHECK(look.styles[2].cutout != look.styles[0].cutout);  // distinct crops per person
  CHECK(look.labels[0].rfind("inria:", 0) == 0);
  // The object in the target's scenario colour now wears the crop's shirt colour.
  CHECK(obstacles[0].colour.r == look.styles[0].clothes.shirt.r);
  CHECK(obstacles[0].colour.g == look.styles[0].clothes.shirt.g);
  const Log a = simulate(s, 3, opt), b = simulate(s, 3, opt);
  REQUIRE(a.frames.size() == b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) CHECK(a.frames[i].data == b.frames[i].data);
  CHECK(a.info.attributes.at("appearance") == b.info.attributes.at("appearance"));
  // A named crop that is not there is an input error naming the field.
  test::TempDir t2("inria");
  const std::string bad =
      "  - {role: target, appearance: inria, inria_crop: nope.png,"
      " path: [{x_m: 2.0, y_m: 0.0}, {x_m: 6.0, y_m: 0.0, speed_mps: 0.35}]}\n";
  const Scenario sb = load_scenario(scenario(t2, bad));
  try {
    simulate(sb, 1, opt);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.field() == "people[0].inria_crop");
  }
}
