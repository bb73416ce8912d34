#include <cmath>

#include <doctest/doctest.h>

#include "tracking/hog_cue.hpp"
#include "tracking/person_region.hpp"

using namespace tagalong;
using namespace tagalong::tracking;

namespace {
// H = the box's x (so a shift is visible in the value); counts the boxes scored.
class XScorer : public RegionScorer {
 public:
  int calls = 0;
  std::size_t boxes = 0;
  double window_aspect() const override { return 0.5; }
  std::vector<double> score(const cv::Mat&, const std::vector<cv::Rect>& b) override {
    ++calls;
    boxes += b.size();
    std::vector<double> out;
    for (const auto& r : b) out.push_back(double(r.x));
    return out;
  }
};
}  // namespace

TEST_CASE("Local centroids put a leg point between the legs and leave a wall point alone") {
  // Two legs 0.3 m apart at x = 2 (3 points each), a wall point 2 m away.
  const std::vector<Eigen::Vector2d> xy = {{2, -0.17}, {2, -0.15}, {2, -0.13}, {2, 0.13}, {2, 0.15}, {2, 0.17}, {2, 2}};
  const auto c = local_centroids(xy, 0.35);
  // Within 0.35 m of (2, -0.17): its own leg and the other one (0.30, 0.32
  // and 0.34 m away), so all six points, mean y 0; likewise from (2, 0.17).
  CHECK(c[0].y() == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(c[0].x() == doctest::Approx(2.0));
  CHECK(c[5].y() == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(c[6].y() == doctest::Approx(2.0));
  // radius 0: the points themselves.
  const auto same = local_centroids(xy, 0);
  for (std::size_t i = 0; i < xy.size(); ++i) CHECK((same[i] - xy[i]).norm() == 0.0);
  // A smaller radius keeps each leg to itself: mean of its three points.
  const auto leg = local_centroids(xy, 0.05);
  CHECK(leg[0].y() == doctest::Approx(-0.15));
}

TEST_CASE("Visible share of a box: the part inside the image over its area") {
  const cv::Size img(640, 480);
  CHECK(visible_share(cv::Rect(10, 10, 100, 100), img) == 1.0);
  CHECK(visible_share(cv::Rect(-50, 0, 100, 100), img) == 0.5);      // left half out
  CHECK(visible_share(cv::Rect(0, -75, 100, 100), img) == 0.25);     // top three quarters out
  CHECK(visible_share(cv::Rect(600, 440, 100, 100), img) == 0.16);   // 40 x 40 of 100 x 100 in
  CHECK(visible_share(cv::Rect(700, 0, 10, 10), img) == 0.0);
  CHECK(visible_share(cv::Rect(0, 0, 0, 0), img) == 0.0);
}

TEST_CASE("Person box: whole at a distance, cut by the frame near the robot; the region is its visible part") {
  const CameraModel cam;  // default intrinsics and mounting
  const cv::Size img(cam.intrinsics().width_px, cam.intrinsics().height_px);
  PersonRegionOptions o;
  // 6 m ahead: the whole person is in view, region == box.
  const auto far_box = person_box(cam, {6.0, 0.0}, o);
  REQUIRE(far_box);
  CHECK(visible_share(*far_box, img) == 1.0);
  CHECK(person_region(cam, {6.0, 0.0}, o) == far_box);
  // 1 m ahead the 1.7 m person is taller than the image shows: the box
  // leaves it, the region is the box clipped to the image.
  const auto near_box = person_box(cam, {1.0, 0.0}, o);
  REQUIRE(near_box);
  const double share = visible_share(*near_box, img);
  CHECK(share < 1.0);
  o.min_visible = 0.0;
  const auto near_region = person_region(cam, {1.0, 0.0}, o);
  REQUIRE(near_region);
  CHECK(*near_region == (*near_box & cv::Rect(0, 0, img.width, img.height)));
  // min_visible above that share: no region.
  o.min_visible = share + 0.01;
  CHECK(!person_region(cam, {1.0, 0.0}, o));
}

TEST_CASE("HOG window: scaled about the box centre, at the window aspect, raised by a share of its height") {
  // 96x240 box at (100, 120): centre (148, 240). Scale 1.3 -> h = 312, w = 156
  // (aspect 0.5) -> x = 148 - 78 = 70, y = 240 - 156 = 84.
  const cv::Rect r(100, 120, 96, 240);
  const cv::Rect w0 = hog_window(r, 1.3, 0.5, 0.0);
  CHECK(w0 == cv::Rect(70, 84, 156, 312));
  // Raise 0.1: up by round(0.1 x 312) = 31 px, same size and x.
  CHECK(hog_window(r, 1.3, 0.5, 0.1) == cv::Rect(70, 53, 156, 312));
  // A negative raise lowers it.
  CHECK(hog_window(r, 1.3, 0.5, -0.1) == cv::Rect(70, 115, 156, 312));
}

TEST_CASE("H cue: window at the classifier's aspect, snapped, shifted by whole cells, scored once per box") {
  TrackerOptions o;
  o.hog_box_scale = 1.0;
  o.hog_snap = 24;
  const cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(0));
  // A 96x240 person box at x = 100: window 120x240 (aspect 0.5) about its
  // centre x = 148 -> x = 88, snapped to the 10 px grid (240 / 24) -> 90.
  const std::vector<std::optional<cv::Rect>> boxes = {cv::Rect(100, 120, 96, 240), std::nullopt,
                                                      cv::Rect(100, 120, 96, 240)};
  XScorer s;
  o.hog_shifts = 0;
  auto h = hog_cue(s, img, boxes, o);
  CHECK(h[0] == 90.0);
  CHECK(std::isnan(h[1]));
  CHECK(h[2] == 90.0);
  CHECK(s.boxes == 1);  // the two equal boxes are scored once
  // One cell to either side: boxes at 80, 90, 100; H is the largest.
  XScorer s1;
  o.hog_shifts = 1;
  h = hog_cue(s1, img, boxes, o);
  CHECK(h[0] == 100.0);
  CHECK(s1.boxes == 3);
  CHECK(s1.calls == 1);
}
