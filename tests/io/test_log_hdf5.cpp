#include <cmath>
#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "io/h5_file.hpp"
#include "io/log_hdf5.hpp"
#include "made_logs.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

void check_same_scan(const LaserScan& a, const LaserScan& b) {
  CHECK(a.stamp_s == b.stamp_s);
  CHECK(a.angle_min_rad == b.angle_min_rad);
  CHECK(a.angle_increment_rad == b.angle_increment_rad);
  CHECK(a.range_min_m == b.range_min_m);
  CHECK(a.range_max_m == b.range_max_m);
  CHECK(a.mount.x_m == b.mount.x_m);
  CHECK(a.mount_height_m == b.mount_height_m);
  REQUIRE(a.ranges_m.size() == b.ranges_m.size());
  CHECK(a.valid == b.valid);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.valid[i]) CHECK(a.ranges_m[i] == b.ranges_m[i]);
}

void check_same_pose(const Pose2& a, const Pose2& b) {
  CHECK(a.x_m == b.x_m);
  CHECK(a.y_m == b.y_m);
  CHECK(a.theta_rad == b.theta_rad);
}

}  // namespace

TEST_CASE("HDF5 log round-trips every part of the log") {
  test::TempDir tmp("log");
  const Log in = test::made_log(25, 37);
  REQUIRE(in.info.invalid_beams == 4);
  const std::string path = tmp.file("a.h5");
  io::write_log_hdf5(in, path);
  const Log out = io::read_log_hdf5(path);

  CHECK(out.info.format == "sim");
  CHECK(out.info.name == "made");
  CHECK(out.info.source_path == "/nowhere/made");
  CHECK(out.info.invalid_beams == 4);
  CHECK(out.info.warnings == in.info.warnings);
  CHECK(out.info.attributes == in.info.attributes);
  REQUIRE(out.scans.size() == in.scans.size());
  for (std::size_t k = 0; k < in.scans.size(); ++k) check_same_scan(in.scans[k], out.scans[k]);
  CHECK(out.scans[1].valid_count() == 33);
  REQUIRE(out.reference_poses.size() == 25);
  REQUIRE(out.scan_odometry.size() == 25);
  check_same_pose(out.reference_poses[7], in.reference_poses[7]);
  check_same_pose(out.scan_odometry[9], in.scan_odometry[9]);
  REQUIRE(out.odometry.size() == in.odometry.size());
  CHECK(out.odometry[5].stamp_s == in.odometry[5].stamp_s);
  CHECK(out.odometry[5].pose.x_m == in.odometry[5].pose.x_m);
  CHECK(out.odometry[5].v_mps == 0.5);
  REQUIRE(out.frames.size() == in.frames.size());
  for (std::size_t i = 0; i < in.frames.size(); ++i) {
    CHECK(out.frames[i].data == in.frames[i].data);
    CHECK(out.frames[i].encoding == "jpeg");
    CHECK(out.frames[i].width_px == 64);
    CHECK(out.frames[i].stamp_s == in.frames[i].stamp_s);
  }
  REQUIRE(out.camera);
  CHECK(out.camera->intrinsics().fx_px == doctest::Approx(in.camera->intrinsics().fx_px));
  CHECK(out.camera->mount().pitch_rad == 0.05);
  REQUIRE(out.truth.size() == 25);
  REQUIRE(out.truth[4].target);
  CHECK(out.truth[4].target->y_m == doctest::Approx(0.4));
  CHECK(out.truth[4].target->visible_fraction == 0.75f);
  CHECK(out.truth[4].others.size() == 1);
  CHECK(out.truth[4].others[0].id == 3);
  CHECK(out.truth[5].others.empty());
  CHECK(out.truth[4].other_in_view);
  CHECK(out.truth[6].beam_owner == in.truth[6].beam_owner);
  check_same_pose(out.truth[3].robot_world, in.truth[3].robot_world);
  REQUIRE(out.legs.size() == in.legs.size());
  CHECK(out.legs[2].legs_m.size() == 2);
  CHECK(out.legs[2].legs_m[1].y() == doctest::Approx(0.8));
}

TEST_CASE("HDF5 log source walks frames with the latest image, odometry and labels") {
  test::TempDir tmp("logsrc");
  Log in = test::made_log(10, 5);
  in.scan_odometry.clear();  // so the source interpolates the 20 Hz odometry
  const std::string path = tmp.file("b.h5");
  io::write_log_hdf5(in, path);
  auto src = io::open_log_hdf5(path);
  CHECK(src->size() == 10);
  CHECK(src->info().name == "made");
  REQUIRE(src->camera());
  LogFrame f;
  std::size_t n = 0, with_legs = 0;
  while (src->next(f)) {
    CHECK(f.index == n);
    REQUIRE(f.odometry);
    // scan k at 100 + 0.1 k, odometry x = 0.5 m/s * (t - 100)
    CHECK(f.odometry->x_m == doctest::Approx(0.05 * double(n)));
    REQUIRE(f.image);
    CHECK(f.image->stamp_s == in.frames[n / 3].stamp_s);
    CHECK(f.image->data == in.frames[n / 3].data);
    REQUIRE(f.truth);
    CHECK(f.truth->beam_owner[n % 5] == 0);
    if (f.legs) ++with_legs;
    ++n;
  }
  CHECK(n == 10);
  CHECK(with_legs == 3);  // scans 0, 4, 8
  CHECK_FALSE(src->next(f));
}

TEST_CASE("HDF5 log source crosses block boundaries with varying beam counts") {
  test::TempDir tmp("logblk");
  Log in;
  in.info.format = "sim";
  for (std::size_t k = 0; k < 5000; ++k) {
    LaserScan s = test::made_scan(k, 3 + k % 7);
    s.sanitize();
    in.scans.push_back(s);
  }
  const std::string path = tmp.file("c.h5");
  io::write_log_hdf5(in, path);
  auto src = io::open_log_hdf5(path);
  LogFrame f;
  std::size_t k = 0;
  while (src->next(f)) {
    REQUIRE(f.scan.size() == 3 + k % 7);
    CHECK(f.scan.ranges_m.back() == in.scans[k].ranges_m.back());
    CHECK_FALSE(f.odometry);
    CHECK_FALSE(f.image);
    ++k;
  }
  CHECK(k == 5000);
}

TEST_CASE("HDF5 log with raw frames stores them as lossless PNG") {
  test::TempDir tmp("lograw");
  Log in = test::made_log(3, 4, false);
  CameraFrame raw;
  raw.encoding = "rgb8";
  raw.width_px = 4;
  raw.height_px = 2;
  for (int i = 0; i < 24; ++i) raw.data.push_back(std::uint8_t(i * 10));
  in.frames.push_back(raw);
  const std::string path = tmp.file("d.h5");
  io::write_log_hdf5(in, path);
  const Log out = io::read_log_hdf5(path);
  REQUIRE(out.frames.size() == 1);
  CHECK(out.frames[0].encoding == "png");
  cv::Mat bgr = cv::imdecode(out.frames[0].data, cv::IMREAD_COLOR);
  REQUIRE(bgr.cols == 4);
  // pixel (0,0) was RGB (0,10,20): BGR (20,10,0)
  CHECK(bgr.at<cv::Vec3b>(0, 0) == cv::Vec3b(20, 10, 0));
  CHECK(bgr.at<cv::Vec3b>(1, 3) == cv::Vec3b(230, 220, 210));
  CHECK_FALSE(out.camera);
}

TEST_CASE("HDF5 log reader refuses broken files with the file and field") {
  test::TempDir tmp("logbad");
  const std::string good = tmp.file("good.h5");
  io::write_log_hdf5(test::made_log(200, 180), good);

  auto refuses = [](const std::string& path, const std::string& field_part) {
    bool refused = false;
    try {
      io::read_log_hdf5(path);
    } catch (const InputError& e) {
      refused = true;
      CHECK(e.file() == path);
      CHECK_MESSAGE(std::string(e.what()).find(field_part) != std::string::npos, e.what());
    }
    CHECK(refused);
  };

  SUBCASE("truncated") {
    const std::string p = tmp.file("trunc.h5");
    std::filesystem::copy_file(good, p);
    std::filesystem::resize_file(p, std::filesystem::file_size(p) * 2 / 3);
    refuses(p, "");
  }
  SUBCASE("not HDF5") {
    const std::string p = tmp.file("text.h5");
    std::ofstream(p) << "FLASER 3 1 2 3\n";
    refuses(p, "HDF5");
  }
  SUBCASE("wrong schema version") {
    const std::string p = tmp.file("v2.h5");
    {
      auto f = h5::File::create(p);
      f.set_attr("/", "tagalong_log_schema", std::int64_t(2));
      f.write("/scan/stamp_s", std::vector<double>{1.0});
    }
    refuses(p, "schema version 2");
  }
  SUBCASE("no schema attribute") {
    const std::string p = tmp.file("plain.h5");
    {
      auto f = h5::File::create(p);
      f.write("/x", std::vector<double>{1.0});
    }
    refuses(p, "tagalong_log_schema");
  }
  SUBCASE("missing dataset") {
    const std::string p = tmp.file("miss.h5");
    {
      auto f = h5::File::create(p);
      f.set_attr("/", "tagalong_log_schema", std::int64_t(1));
      f.write("/scan/stamp_s", std::vector<double>{1.0, 2.0});
      f.write("/scan/angle_min_rad", std::vector<float>{0, 0});
    }
    refuses(p, "/scan/angle_increment_rad");
  }
  SUBCASE("wrong beam count") {
    const std::string p = tmp.file("beams.h5");
    {
      auto f = h5::File::create(p);
      f.set_attr("/", "tagalong_log_schema", std::int64_t(1));
      const std::vector<float> z2(2, 0.0f);
      f.write("/scan/stamp_s", std::vector<double>{1.0, 2.0});
      for (const char* n : {"/scan/angle_min_rad", "/scan/angle_increment_rad", "/scan/range_min_m", "/scan/range_max_m"})
        f.write(n, z2);
      f.write("/scan/mount", std::vector<double>(8, 0.0), {2, 4});
      f.write("/scan/beam_offset", std::vector<std::uint64_t>{0, 3});
      f.write("/scan/beam_count", std::vector<std::uint32_t>{3, 3});  // 6 beams claimed
      f.write("/scan/ranges_m", std::vector<float>(5, 1.0f));      // 5 stored
      f.write("/scan/valid", std::vector<std::uint8_t>(5, 1));
    }
    refuses(p, "/scan/beam_offset");
  }
}
