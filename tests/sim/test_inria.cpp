// Real pedestrian appearance: grabCut cut-outs of INRIA crops drawn as
// upright figures. The cutting and drawing are tested on a synthetic crop
// (no data needed); the real crops where ../shared/data/inria/pos exists.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "experiments/sim/appearance.hpp"
#include "experiments/sim/camera_render.hpp"
#include "experiments/sim/inria_cutout.hpp"
#include "experiments/sim/simulator.hpp"
#include "sim_test_util.hpp"
#include "vision/color_histogram.hpp"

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

namespace {
// A made cut-out, 100 x 48: head at columns 36-41 (rows 0-14), a 10 px torso
// at columns 34-43 (rows 15-59), legs below; `slab` > 0 adds that many
// columns of kept background left of the torso over rows 15-59.
Cutout made_cutout(int slab, const std::string& source = "crop000001a.png") {
  Cutout c;
  c.bgra = cv::Mat(100, 48, CV_8UC4, cv::Scalar(90, 60, 40, 0));
  auto keep = [&](int u0, int u1, int v0, int v1) {
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) c.bgra.at<cv::Vec4b>(v, u)[3] = 255;
  };
  keep(36, 41, 0, 14);
  keep(34, 43, 15, 59);
  keep(34, 37, 60, 99);
  keep(40, 43, 60, 99);
  if (slab > 0) keep(34 - slab, 33, 15, 59);
  c.coverage = 0.25;
  c.source = source;
  return c;
}
}  // namespace

TEST_CASE("Unusable cut-outs: background kept beside the person, cyclists") {
  // Spine = the head's centre, 39.0; torso 5 px either side: even.
  CHECK(mask_symmetry(made_cutout(0).bgra) == doctest::Approx(1.0));
  CHECK(usable(made_cutout(0)));
  // 10 columns of background on the left: 15 px left against 5 right.
  CHECK(mask_symmetry(made_cutout(10).bgra) == doctest::Approx(5.0 / 15.0));
  CHECK(usable(made_cutout(10)));
  // 34 columns (a wall kept by grabCut): 39 against 5, lopsided.
  CHECK(mask_symmetry(made_cutout(34).bgra) == doctest::Approx(5.0 / 39.0));
  CHECK_FALSE(usable(made_cutout(34)));
  // INRIA's cyclist crops, whatever their mask.
  CHECK_FALSE(usable(made_cutout(0, "person_and_bike_030a.png")));
  CHECK(mask_symmetry(cv::Mat()) == 0.0);
}

TEST_CASE("An obstacle in the target's own colours: the cut-out's patchwork, rendered on its face") {
  // The made cut-out's pixels get random colours; its fully opaque 4x4 cells
  // (on the 4-pixel grid) are found below.
  Cutout c = made_cutout(0);
  cv::Mat bgr(c.bgra.size(), CV_8UC3);
  cv::RNG(7).fill(bgr, cv::RNG::UNIFORM, cv::Scalar(0, 0, 0), cv::Scalar(256, 256, 256));
  for (int v = 0; v < c.bgra.rows; ++v)
    for (int u = 0; u < c.bgra.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      cv::Vec4b& q = c.bgra.at<cv::Vec4b>(v, u);
      q = {p[0], p[1], p[2], q[3]};
    }
  std::vector<cv::Mat> cells;
  for (int y = 0; y + 4 <= c.bgra.rows; y += 4)
    for (int x = 0; x + 4 <= c.bgra.cols; x += 4) {
      bool opaque = true;
      for (int v = y; v < y + 4; ++v)
        for (int u = x; u < x + 4; ++u) opaque = opaque && c.bgra.at<cv::Vec4b>(v, u)[3] == 255;
      if (opaque) cells.push_back(bgr(cv::Rect(x, y, 4, 4)));
    }
  REQUIRE(cells.size() > 20);
  cv::Mat all_cells;
  cv::hconcat(cells, all_cells);
  // A texture of exactly two rounds of the cells uses each cell twice: its
  // histogram is the opaque cells' exactly.
  const int n = int(cells.size());
  const cv::Mat tex = cutout_patchwork(c, 4 * n, 8, 4, 11);
  REQUIRE(tex.size() == cv::Size(4 * n, 8));
  const auto h_tex = vision::hs_histogram_sampled(tex, cv::Rect(0, 0, tex.cols, tex.rows), 0);
  const auto h_cells = vision::hs_histogram_sampled(all_cells, cv::Rect(0, 0, all_cells.cols, all_cells.rows), 0);
  CHECK(vision::bhattacharyya(h_tex, h_cells) == doctest::Approx(1.0).epsilon(1e-6));
  // Shuffled: the cells are not in the cut-out's order.
  cv::Mat first_round = tex(cv::Rect(0, 0, 4 * n, 4));
  CHECK(cv::norm(first_round, all_cells, cv::NORM_INF) > 0);
  CHECK(cutout_patchwork(Cutout{}, 10, 10, 4, 1).empty());

  // Rendered: a box wearing a one-colour patchwork (blue) shows it (lit),
  // where the plain box shows its own colour (red).
  OpenFloor f;
  Cutout blue = made_cutout(0);
  for (int v = 0; v < blue.bgra.rows; ++v)
    for (int u = 0; u < blue.bgra.cols; ++u) {
      cv::Vec4b& q = blue.bgra.at<cv::Vec4b>(v, u);
      q = {200, 60, 30, q[3]};
    }
  Obstacle box;
  box.x_m = 3.0;
  box.y_m = 0.0;
  box.size_x_m = 0.4;
  box.size_y_m = 0.5;
  box.height_m = 1.2;
  box.colour = {220, 30, 30};
  f.world.obstacles = {box};
  const Pose2 robot(0, 0, 0);
  auto centre_px = [&](const CameraRenderer& r) {
    const auto figs = r.figures(robot, {}, {}, 0.0);
    REQUIRE(figs.size() == 1);
    const cv::Mat img = r.render(robot, figs, {}, {}, 0.0);
    const auto uv = f.cam.project({2.8, 0.0, 0.6});
    return img.at<cv::Vec3b>(int(uv->y()), int(uv->x()));
  };
  const cv::Vec3b plain = centre_px(CameraRenderer(f.world, *f.grid, f.cam, 0.0, 1));
  CHECK(plain[2] > 150);
  CHECK(plain[0] < 90);
  f.world.obstacles[0].texture = std::make_shared<const cv::Mat>(cutout_patchwork(blue, 20, 60, 4, 3));
  const cv::Vec3b worn = centre_px(CameraRenderer(f.world, *f.grid, f.cam, 0.0, 1));
  CHECK(worn[0] > 150);
  CHECK(worn[2] < 90);
}

TEST_CASE("Drawing crops skips a long block of cyclists instead of giving up") {
  // 45 cyclist crops sort after the one usable crop: from any start the draw
  // must reach it (before, 40 tries inside the block left the target procedural).
  test::TempDir tmp("inria-bikes");
  const std::string pos = tmp.file("pos");
  std::filesystem::create_directories(pos);
  const char* had = std::getenv("TAGALONG_CACHE");
  const std::string saved = had ? had : "";
  setenv("TAGALONG_CACHE", tmp.file("cache").c_str(), 1);
  const cv::Mat crop = synthetic_crop();
  cv::imwrite(pos + "/crop_a.png", crop);
  for (int b = 0; b < 45; ++b) cv::imwrite(pos + "/person_and_bike_" + std::to_string(100 + b) + "a.png", crop);
  const std::string people =
      "  - {role: target, appearance: inria, clothes: {shirt: [200, 30, 30]},"
      " path: [{x_m: 2.0, y_m: 0.0}, {x_m: 6.0, y_m: 0.0, speed_mps: 0.35}]}\n";
  const Scenario s = load_scenario(scenario(tmp, people));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::vector<Obstacle> none;
    const Appearance look = choose_appearance(s, pos, seed, none);
    CHECK(look.labels[0] == "inria:crop_a.png");
  }
  CHECK(is_cyclist_crop("/x/person_and_bike_030a.png"));
  CHECK_FALSE(is_cyclist_crop("crop001001a.png"));
  if (had) setenv("TAGALONG_CACHE", saved.c_str(), 1);
  else unsetenv("TAGALONG_CACHE");
}
