#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "io/log_parsers.hpp"
#include "io/log_reader.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

std::string flaser(const std::vector<double>& r, const Pose2& p, const Pose2& o, double ts) {
  std::ostringstream s;
  s.precision(10);
  s << "FLASER " << r.size();
  for (double x : r) s << ' ' << x;
  s << ' ' << p.x_m << ' ' << p.y_m << ' ' << p.theta_rad << ' ' << o.x_m << ' ' << o.y_m << ' ' << o.theta_rad << ' '
    << ts << " host " << ts << "\n";
  return s.str();
}

std::string odom(const Pose2& p, double ts) {
  std::ostringstream s;
  s.precision(10);
  s << "ODOM " << p.x_m << ' ' << p.y_m << ' ' << p.theta_rad << " 0.3 0.1 0 " << ts << " host " << ts << "\n";
  return s.str();
}

void write_gz(const std::string& path, const std::string& text) {
  gzFile g = gzopen(path.c_str(), "wb");
  gzwrite(g, text.data(), unsigned(text.size()));
  gzclose(g);
}

std::string error_of(const std::string& text) {
  try {
    io::parse_carmen("made.log", text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("CARMEN FLASER: beams, angles, stamps, params and bad ranges") {
  const std::string text =
      "# comment\nPARAM robot_frontlaser_offset 0.25 nohost 0\nPARAM laser_front_laser_fov 3.14159265358979 nohost 0\n" +
      flaser({1.0, 2.0, NAN, -1.0, 90.0}, {1, 2, 0.5}, {1.1, 2.1, 0.4}, 10.0) + "NEFF 12\n" +
      flaser({1, 2, 3, 4, 5}, {1, 2, 0.5}, {1.2, 2.2, 0.4}, 9.5) + "SYNC x\n";
  const Log log = io::parse_carmen("made.log", text);
  CHECK(log.info.format == "carmen");
  REQUIRE(log.scans.size() == 2);
  const LaserScan& s = log.scans[0];
  CHECK(s.size() == 5);
  CHECK(s.angle_min_rad == doctest::Approx(-M_PI / 2));
  CHECK(s.angle_increment_rad == doctest::Approx(M_PI / 4));
  CHECK(s.stamp_s == 10.0);
  CHECK(s.mount.x_m == 0.25);
  CHECK(s.valid == std::vector<std::uint8_t>{1, 1, 0, 0, 0});  // NaN, negative, the no-return cluster at 90 m
  CHECK(log.info.invalid_beams == 3);
  CHECK(log.info.non_monotonic_stamps == 1);  // 9.5 after 10.0
  CHECK(log.info.attributes.at("param.robot_frontlaser_offset") == "0.25");
  CHECK(log.info.attributes.at("skipped.NEFF") == "1");
  CHECK(log.info.attributes.at("skipped.SYNC") == "1");
  // Raw log (pose != odometry fields): odometry from the laser lines, no reference.
  REQUIRE(log.scan_odometry.size() == 2);
  CHECK(log.scan_odometry[1].x_m == 1.2);
  CHECK(log.reference_poses.empty());
  // An even count straddles the axis: 4 beams over pi at pi/4, first at -3pi/8.
  const Log even = io::parse_carmen("m", flaser({1, 1, 1, 1}, {}, {}, 0));
  CHECK(even.scans[0].angle_min_rad == doctest::Approx(-3 * M_PI / 8));
  CHECK(even.scans[0].angle_increment_rad == doctest::Approx(M_PI / 4));
}

TEST_CASE("CARMEN range_max: the log's no-return cluster, or a given limit") {
  std::string text;
  for (int k = 0; k < 20; ++k) text += flaser({1.0, 50.0, 49.9, 10.0, 30.0, 3.0}, {}, {}, k);
  const Log a = io::parse_carmen("m", text);
  // 50.0 and 49.9 lie within 1 % of the largest reading: no return.
  CHECK(a.scans[0].range_max_m == doctest::Approx(49.5));
  CHECK(a.scans[0].valid == std::vector<std::uint8_t>{1, 0, 0, 1, 1, 1});
  CHECK(a.info.invalid_beams == 40);
  io::LogReadOptions o;
  o.carmen_range_max_m = 81.9;
  const Log b = io::parse_carmen("m", text, o);
  CHECK(b.scans[0].range_max_m == doctest::Approx(81.9));
  CHECK(b.info.invalid_beams == 0);
  // Without a cluster at the top nothing is invalid.
  std::string spread;
  for (int k = 0; k < 2000; ++k) spread += flaser({1.0 + k * 0.01}, {}, {}, k);
  CHECK(io::parse_carmen("m", spread).info.invalid_beams == 0);
}

TEST_CASE("CARMEN corrected log: raw odometry increments are recovered from ODOM lines") {
  // Known motion: the robot drives increments inc[k]; odometry sees them
  // exactly; the "corrected" poses are the odometry poses plus a drift that
  // the correction removed. Each scan is followed by the anchor ODOM (stamp
  // 0) at the corrected pose, then ODOM samples continuing from it.
  std::vector<Pose2> inc = {{0.5, 0.0, 0.1}, {0.4, 0.05, -0.2}, {0.3, -0.02, 0.3}, {0.6, 0.0, 0.0}};
  std::vector<Pose2> corrected = {{2.0, 1.0, 0.3}};
  for (std::size_t k = 0; k < inc.size(); ++k)
    corrected.push_back(corrected.back() * inc[k] * Pose2(0.02 * double(k + 1), -0.01, 0.005));  // drift
  std::string text = "PARAM robot_frontlaser_offset 0.0 nohost 0\n";
  for (std::size_t k = 0; k < corrected.size(); ++k) {
    text += flaser({1, 2, 3}, corrected[k], corrected[k], double(k));
    text += odom(corrected[k], 0.0);
    text += "NEFF 3\n";
    if (k < inc.size()) {
      // half-way sample, then the full increment, stamped at the next scan
      text += odom(corrected[k] * Pose2(inc[k].x_m / 2, inc[k].y_m / 2, inc[k].theta_rad / 2), double(k) + 0.5);
      text += odom(corrected[k] * inc[k], double(k + 1));
    }
  }
  const Log log = io::parse_carmen("made.log", text);
  REQUIRE(log.scans.size() == 5);
  REQUIRE(log.reference_poses.size() == 5);
  REQUIRE(log.scan_odometry.size() == 5);
  CHECK(log.odometry.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) CHECK(log.reference_poses[k].x_m == doctest::Approx(corrected[k].x_m));
  for (std::size_t k = 0; k < inc.size(); ++k) {
    const Pose2 got = log.scan_odometry[k].between(log.scan_odometry[k + 1]);
    CHECK(got.x_m == doctest::Approx(inc[k].x_m).epsilon(1e-6));
    CHECK(got.y_m == doctest::Approx(inc[k].y_m).epsilon(1e-6));
    CHECK(got.theta_rad == doctest::Approx(inc[k].theta_rad).epsilon(1e-6));
    // ...which differ from the corrected increments by the drift
    const Pose2 ref = log.reference_poses[k].between(log.reference_poses[k + 1]);
    CHECK(std::abs(ref.x_m - got.x_m) > 0.01);
  }
  CHECK(log.scan_odometry[0].x_m == corrected[0].x_m);
  CHECK(log.info.attributes.at("carmen_odometry").find("recovered") != std::string::npos);
}

TEST_CASE("CARMEN ROBOTLASER1 gives its own angles, range limit and laser mount") {
  std::ostringstream s;
  s << "ROBOTLASER1 0 -1.0 2.0 0.5 20.0 0.01 0 5 1 2 3 4 25 0 "
    << "1.1 2.0 0.5  1.0 2.0 0.5  0 0 0 0 0 77.5 host 77.5\n";
  const Log log = io::parse_carmen("m", s.str());
  REQUIRE(log.scans.size() == 1);
  const LaserScan& l = log.scans[0];
  CHECK(l.angle_min_rad == -1.0f);
  CHECK(l.angle_increment_rad == 0.5f);
  CHECK(l.range_max_m == 20.0f);
  CHECK(l.stamp_s == 77.5);
  CHECK(l.valid == std::vector<std::uint8_t>{1, 1, 1, 1, 0});
  CHECK(l.mount.x_m == doctest::Approx(0.1 * std::cos(0.5)));
  CHECK(l.mount.y_m == doctest::Approx(-0.1 * std::sin(0.5)));
}

TEST_CASE("CARMEN laser type chosen by scan_topic; the first seen by default") {
  const std::string text = "RLASER 2 1 1 0 0 0 0 0 0 1 h 1\n" + flaser({1, 2}, {}, {}, 2) + flaser({1, 2}, {}, {}, 3);
  CHECK(io::parse_carmen("m", text).scans.size() == 1);
  CHECK(io::parse_carmen("m", text).scans[0].mount.theta_rad == doctest::Approx(M_PI));
  io::LogReadOptions o;
  o.scan_topic = "FLASER";
  CHECK(io::parse_carmen("m", text, o).scans.size() == 2);
  o.max_scans = 1;
  CHECK(io::parse_carmen("m", text, o).scans.size() == 1);
}

TEST_CASE("CARMEN broken lines are refused naming the line and field") {
  CHECK(error_of("FLASER 5 1 2 3 0 0 0 0 0 0 1 h 1\n").find("line 1 (FLASER)") != std::string::npos);
  CHECK(error_of("PARAM a b\nFLASER 5 1 2 3\n").find("wrong beam count") != std::string::npos);
  CHECK(error_of("FLASER -3 1\n").find("beam count -3") != std::string::npos);
  CHECK(error_of("FLASER 99999999999 1\n").find("out of range") != std::string::npos);
  CHECK(error_of("FLASER 2 1 2 0 0 0 0 0 0\n").find("timestamp") != std::string::npos);
  CHECK(error_of("ODOM 1 2 x 0 0 0 1 h 1\n").find("line 1 (ODOM)") != std::string::npos);
  CHECK(error_of("FLASER 1 1 nan 0 0 0 0 0 1 h 1\n").find("not finite") != std::string::npos);
  // a log with no laser at all is not an error, just empty
  CHECK(io::parse_carmen("m", "PARAM a b\n").scans.empty());
}

TEST_CASE("CARMEN gzip: read like plain text; a truncated stream is a counted warning") {
  test::TempDir tmp("carmgz");
  std::string text;
  for (int k = 0; k < 400; ++k) text += flaser(std::vector<double>(180, 1.0 + k * 0.001), {}, {}, double(k));
  std::ofstream(tmp.file("a.log")) << text;
  write_gz(tmp.file("a.log.gz"), text);
  CHECK(io::read_carmen(tmp.file("a.log")).scans.size() == 400);
  const Log gz = io::read_log(tmp.file("a.log.gz"));
  CHECK(gz.info.format == "carmen");
  CHECK(gz.scans.size() == 400);
  CHECK(gz.info.warnings.empty());
  std::filesystem::copy_file(tmp.file("a.log.gz"), tmp.file("t.log.gz"));
  std::filesystem::resize_file(tmp.file("t.log.gz"), std::filesystem::file_size(tmp.file("a.log.gz")) / 2);
  const Log t = io::read_carmen(tmp.file("t.log.gz"));
  CHECK(t.scans.size() > 0);
  CHECK(t.scans.size() < 400);
  REQUIRE(t.info.warnings.size() == 1);
  CHECK(t.info.warnings[0].find("truncated gzip") != std::string::npos);
  // corrupt deflate data is an error
  std::string bytes;
  {
    std::ifstream in(tmp.file("a.log.gz"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (std::size_t i = 20; i < 60; ++i) bytes[i] = char(0xff);
  std::ofstream(tmp.file("c.log.gz"), std::ios::binary) << bytes;
  CHECK_THROWS_AS(io::read_carmen(tmp.file("c.log.gz")), InputError);
  CHECK_THROWS_AS(io::read_carmen(tmp.file("none.log")), InputError);
}

TEST_CASE("DP-SLAM text: odometry and 181 beams per scan") {
  std::string text = "Odometry 1.0 2.0 0.5\nLaser 3 1.0 8.191 2.5\nOdometry 1.5 2.0 0.6\nLaser 3 1 1 1\n";
  const Log log = io::parse_dpslam("loop.log", text);
  REQUIRE(log.scans.size() == 2);
  CHECK(log.scans[0].angle_min_rad == doctest::Approx(-M_PI / 2));
  CHECK(log.scans[0].angle_increment_rad == doctest::Approx(M_PI / 2));
  CHECK(log.scans[0].valid == std::vector<std::uint8_t>{1, 0, 1});  // max reading is no return
  CHECK(log.scans[1].stamp_s == doctest::Approx(0.1));
  REQUIRE(log.scan_odometry.size() == 2);
  CHECK(log.scan_odometry[1].x_m == 1.5);
  CHECK(log.odometry.size() == 2);
  CHECK_THROWS_AS(io::parse_dpslam("m", "Laser 3 1 1 1\n"), InputError);
  CHECK_THROWS_AS(io::parse_dpslam("m", "Odometry 1 2 3\nLaser 4 1 1 1\n"), InputError);
  CHECK_THROWS_AS(io::parse_dpslam("m", "Odometry 1 2\n"), InputError);
  CHECK_THROWS_AS(io::parse_dpslam("m", "Sonar 1 2\n"), InputError);
}

TEST_CASE("read_log tells the formats apart by content") {
  test::TempDir tmp("detect");
  std::ofstream(tmp.file("a.txt")) << "Odometry 0 0 0\nLaser 2 1 1\n";
  std::ofstream(tmp.file("b.txt")) << "# x\nODOM 0 0 0 0 0 0 1 h 1\n";
  std::ofstream(tmp.file("c.txt")) << "hello\n";
  std::ofstream(tmp.file("d.bag")) << "#ROSBAG V2.0\n";
  CHECK(io::detect_log_format(tmp.file("a.txt")) == "dpslam");
  CHECK(io::detect_log_format(tmp.file("b.txt")) == "carmen");
  CHECK(io::detect_log_format(tmp.file("d.bag")) == "rosbag");
  CHECK_THROWS_AS(io::detect_log_format(tmp.file("c.txt")), InputError);
  CHECK_THROWS_AS(io::read_log(tmp.file("missing")), InputError);
  CHECK(io::read_log(tmp.file("a.txt")).info.format == "dpslam");
  auto src = io::open_log(tmp.file("a.txt"));
  LogFrame f;
  CHECK(src->next(f));
  CHECK_FALSE(src->next(f));
}

TEST_CASE("shared data: exact scan and beam counts of every CARMEN log, recovered odometry close to corrected") {
  const std::string dir = REQUIRE_SHARED_DATA("carmen");
  const std::map<std::string, std::pair<std::size_t, std::size_t>> expect = {
      {"intel", {910, 180}},     {"freiburg-079", {4791, 360}}, {"aces", {440, 180}},    {"csail", {406, 361}},
      {"freiburg-101", {292, 360}}, {"fhw", {488, 180}},        {"seattle", {241, 361}}, {"edmonton", {340, 180}}};
  for (const auto& [name, counts] : expect) {
    CAPTURE(name);
    const Log log = io::read_log(dir + "/" + name + "-corrected.log.gz");
    CHECK(log.info.format == "carmen");
    CHECK(log.scans.size() == counts.first);
    CHECK(log.scans.front().size() == counts.second);
    CHECK(log.reference_poses.size() == counts.first);
    CHECK(log.scan_odometry.size() == counts.first);
    // Every log writes "no return" as a cluster at its largest reading
    // (intel: 4,172 beams at 81.83 m).
    CHECK(log.info.invalid_beams > 0);
    if (name == "intel") CHECK(log.info.invalid_beams == 4172);
    // README: median gap between the odometry and the corrected increment 2-9 cm.
    std::vector<double> gap;
    for (std::size_t k = 0; k + 1 < log.scans.size(); ++k) {
      const Pose2 o = log.scan_odometry[k].between(log.scan_odometry[k + 1]);
      const Pose2 r = log.reference_poses[k].between(log.reference_poses[k + 1]);
      gap.push_back(std::hypot(o.x_m - r.x_m, o.y_m - r.y_m));
    }
    std::nth_element(gap.begin(), gap.begin() + long(gap.size() / 2), gap.end());
    const double median = gap[gap.size() / 2];
    CHECK(median > 0.005);
    CHECK(median < 0.12);
  }
}

TEST_CASE("shared data: DP-SLAM loop5 has 551 scans of 181 beams") {
  const std::string dir = REQUIRE_SHARED_DATA("misc/dpslam");
  const Log log = io::read_log(dir + "/loop5.log");
  CHECK(log.info.format == "dpslam");
  CHECK(log.scans.size() == 551);
  CHECK(log.scans[0].size() == 181);
  CHECK(log.odometry.size() == 551);
}
