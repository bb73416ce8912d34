#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "io/log_parsers.hpp"
#include "io/log_reader.hpp"
#include "io/rosbag_writer.hpp"
#include "made_logs.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

std::string input_error(const std::string& path, const io::LogReadOptions& o = {}) {
  try {
    io::read_log(path, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("ROS bag: scans, odometry, compressed images and leg labels read back from a made bag") {
  if (!io::rosbag_supported()) {
    MESSAGE("SKIPPED: built without rosbag_storage");
    return;
  }
  test::TempDir tmp("bag");
  Log in = test::made_log(12, 9);
  in.scans[3].ranges_m[4] = std::numeric_limits<float>::quiet_NaN();
  const std::string path = tmp.file("a.bag");
  io::RosbagTopics topics;
  topics.scan_delay_s = 0.02;  // received a little after the stamp, as on a robot
  io::write_rosbag(in, path, topics);
  CHECK(io::detect_log_format(path) == "rosbag");
  const Log out = io::read_log(path);
  CHECK(out.info.format == "rosbag");
  REQUIRE(out.scans.size() == 12);
  CHECK(out.scans[5].stamp_s == doctest::Approx(in.scans[5].stamp_s).epsilon(1e-9));
  CHECK(out.scans[5].ranges_m == in.scans[5].ranges_m);
  CHECK(out.scans[5].angle_increment_rad == in.scans[5].angle_increment_rad);
  CHECK(out.scans[5].range_max_m == 8.0f);
  CHECK_FALSE(out.scans[3].is_valid(4));
  CHECK(out.info.invalid_beams == in.info.invalid_beams + 1);
  REQUIRE(out.odometry.size() == in.odometry.size());
  CHECK(out.odometry[7].pose.x_m == doctest::Approx(in.odometry[7].pose.x_m));
  CHECK(out.odometry[7].v_mps == 0.5);
  REQUIRE(out.frames.size() == in.frames.size());
  CHECK(out.frames[1].data == in.frames[1].data);
  CHECK(out.frames[1].encoding == "jpeg");
  CHECK(out.frames[1].width_px == 64);  // read from the JPEG header
  CHECK(out.frames[1].height_px == 48);
  // Labels carry no stamp in the bag: each is matched to its scan by receive time.
  REQUIRE(out.legs.size() == in.legs.size());
  for (std::size_t i = 0; i < in.legs.size(); ++i) {
    CHECK(out.legs[i].stamp_s == doctest::Approx(in.legs[i].stamp_s).epsilon(1e-9));
    CHECK(out.legs[i].legs_m.size() == 2);
  }
  CHECK(out.info.attributes.at("topic.scan") == "/scan");
}

TEST_CASE("ROS bag: topics chosen by name; a missing topic and broken files are clear errors") {
  if (!io::rosbag_supported()) {
    MESSAGE("SKIPPED: built without rosbag_storage");
    return;
  }
  test::TempDir tmp("bagbad");
  const std::string path = tmp.file("a.bag");
  io::write_rosbag(test::made_log(30, 100, false), path);
  io::LogReadOptions o;
  o.scan_topic = "/front_scan";
  const std::string e = input_error(path, o);
  CHECK(e.find("/front_scan") != std::string::npos);
  CHECK(e.find("/scan (sensor_msgs/LaserScan)") != std::string::npos);
  o.scan_topic = "/odom";
  CHECK(input_error(path, o).find("not a laser scan type") != std::string::npos);
  o.scan_topic = "/scan";
  o.max_scans = 7;
  CHECK(io::read_log(path, o).scans.size() == 7);

  const auto size = std::filesystem::file_size(path);
  for (double frac : {0.0, 0.1, 0.5, 0.9, 0.99}) {
    CAPTURE(frac);
    const std::string p = tmp.file("t.bag");
    std::filesystem::remove(p);
    std::filesystem::copy_file(path, p);
    std::filesystem::resize_file(p, std::max<std::uintmax_t>(13, std::uintmax_t(double(size) * frac)));
    CHECK(input_error(p).find(p) != std::string::npos);
  }
  std::ofstream(tmp.file("h.bag")) << "#ROSBAG V2.0\nrubbish rubbish rubbish";
  CHECK_FALSE(input_error(tmp.file("h.bag")).empty());
}

TEST_CASE("encoded_image_size reads JPEG and PNG headers") {
  cv::Mat img(37, 53, CV_8UC3, cv::Scalar(1, 2, 3));
  std::vector<std::uint8_t> jpg, png;
  cv::imencode(".jpg", img, jpg);
  cv::imencode(".png", img, png);
  CHECK(io::encoded_image_size(jpg) == std::pair<int, int>(53, 37));
  CHECK(io::encoded_image_size(png) == std::pair<int, int>(53, 37));
  CHECK(io::encoded_image_size({1, 2, 3}) == std::pair<int, int>(0, 0));
  jpg.resize(10);
  CHECK(io::encoded_image_size(jpg) == std::pair<int, int>(0, 0));
}

TEST_CASE("shared data: labelled leg bags have a label of 1-4 legs for every scan") {
  const std::string dir = REQUIRE_SHARED_DATA("legs/labelled");
  for (const char* name : {"positive_1_extracted", "positive_2_extracted", "positive_3_extracted", "positive_4_extracted"}) {
    CAPTURE(name);
    const Log log = io::read_log(dir + std::string("/") + name + ".bag");
    REQUIRE(!log.scans.empty());
    CHECK(log.scans[0].size() == 768);
    CHECK(log.scans[0].range_max_m == doctest::Approx(11.0));
    CHECK(log.legs.size() == log.scans.size());
    auto src = make_log_source(log);
    LogFrame f;
    std::size_t labelled = 0;
    while (src->next(f)) {
      REQUIRE(f.legs);
      CHECK(f.legs->legs_m.size() >= 1);
      CHECK(f.legs->legs_m.size() <= 4);
      ++labelled;
    }
    CHECK(labelled == log.scans.size());
  }
}

TEST_CASE("shared data: scan_tools demo.bag (corrupt index, whole chunks) reads its 360 scans") {
  const std::string dir = REQUIRE_SHARED_DATA("misc/scan_tools");
  const Log log = io::read_log(dir + "/demo.bag");
  CHECK(log.scans.size() == 360);
  CHECK(log.scans[0].size() == 681);
  CHECK(log.scans[0].range_max_m == doctest::Approx(5.6));
  CHECK(log.info.non_monotonic_stamps == 0);
  CHECK(log.scans.back().stamp_s - log.scans.front().stamp_s == doctest::Approx(36).epsilon(0.05));
}
