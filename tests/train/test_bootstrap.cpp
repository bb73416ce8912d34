#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "train/bootstrap.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("hard-negative mining returns the frame windows the model scores above the threshold") {
  test::TempDir dir("boot");
  // A model of one weak learner that fires on everything (all outputs +1):
  // every window is a false positive, so mining returns exactly the cap.
  BoostedModel m;
  m.bins = 2;
  m.feature = {0};
  m.lo = {0.f};
  m.inv_width = {1.f};
  m.outputs = {1.f, 1.f};
  cv::Mat frame(72, 90, CV_8UC1);
  cv::randu(frame, 0, 255);
  cv::imwrite(dir.file("a.png"), frame);
  cv::imwrite(dir.file("b.png"), frame);
  std::ofstream(dir.file("notes.txt")) << "not an image";
  BootstrapOptions o;
  o.frames_dir = dir.path.string();
  o.max_negatives = 10;
  const MinedNegatives mined = mine_hard_negatives(m, o, 2);
  CHECK(mined.frames == 2);
  CHECK(mined.crops.size() == 10);  // 5 per frame
  CHECK(mined.false_positives == mined.windows_scanned);
  CHECK(mined.crops[0].size() == cv::Size(18, 36));
  // Outputs all -1: nothing above the threshold.
  m.outputs = {-1.f, -1.f};
  const MinedNegatives none = mine_hard_negatives(m, o, 1);
  CHECK(none.crops.empty());
  CHECK(none.windows_scanned > 0);
  o.frames_dir = dir.file("nope");
  CHECK_THROWS_AS(mine_hard_negatives(m, o, 1), InputError);
}
