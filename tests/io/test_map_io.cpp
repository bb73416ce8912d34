#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "io/map_io.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("MovingAI map: passable and blocked cells, rows flipped so pictures look like the file") {
  test::TempDir tmp("mai");
  const std::string p = tmp.file("a.map");
  write_text(p, "type octile\nheight 3\nwidth 4\nmap\n.@TG\nSWO.\n....\n");
  const OccupancyGrid g = io::read_movingai_map(p);
  CHECK(g.width == 4);
  CHECK(g.height == 3);
  CHECK(g.resolution_m == 1.0);
  // file row 0 is iy = 2
  CHECK(g.at(0, 2) == Cell::Free);
  CHECK(g.at(1, 2) == Cell::Occupied);
  CHECK(g.at(2, 2) == Cell::Occupied);
  CHECK(g.at(3, 2) == Cell::Free);
  CHECK(g.at(0, 1) == Cell::Free);
  CHECK(g.at(1, 1) == Cell::Occupied);
  CHECK(g.at(2, 1) == Cell::Occupied);
  CHECK(g.count(Cell::Occupied) == 4);
  CHECK(g.count(Cell::Free) == 8);
  CHECK(io::movingai_cell(1, 0, 3) == Eigen::Vector2i(1, 2));
  CHECK(io::read_map(p).cells == g.cells);
}

TEST_CASE("MovingAI map: broken files are refused naming the line") {
  test::TempDir tmp("maibad");
  const std::string p = tmp.file("b.map");
  write_text(p, "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("line 6: unknown map cell 'x' in column 2") !=
        std::string::npos);
  write_text(p, "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("row of 2 cells") != std::string::npos);
  write_text(p, "type octile\nheight 3\nwidth 3\nmap\n...\n...\n");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("has 2 rows") != std::string::npos);
  write_text(p, "type octile\nheight 3\nmap\n...\n");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("width: missing") != std::string::npos);
  write_text(p, "type octile\nheight 99999999\nwidth 99999999\nmap\n");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("too large") != std::string::npos);
  write_text(p, "");
  CHECK(input_error([&] { io::read_movingai_map(p); }).find("'map' line") != std::string::npos);
  CHECK_THROWS_AS(io::read_movingai_map(tmp.file("none.map")), InputError);
}

TEST_CASE("MovingAI scenarios parse and bad lines are refused") {
  test::TempDir tmp("scen");
  const std::string p = tmp.file("a.map.scen");
  write_text(p, "version 1\n0\tmaps/a.map\t4\t3\t0\t0\t3\t2\t3.41421356\n2\tmaps/a.map\t4\t3\t1\t1\t2\t1\t1\n");
  const auto probs = io::read_movingai_scen(p);
  REQUIRE(probs.size() == 2);
  CHECK(probs[0].bucket == 0);
  CHECK(probs[0].map == "maps/a.map");
  CHECK(probs[0].map_width == 4);
  CHECK(probs[0].goal_x == 3);
  CHECK(probs[0].goal_y == 2);
  CHECK(probs[0].optimal_length == doctest::Approx(3.41421356));
  CHECK(probs[1].bucket == 2);
  write_text(p, "version 2\n");
  CHECK(input_error([&] { io::read_movingai_scen(p); }).find("this reader knows 1") != std::string::npos);
  write_text(p, "version 1\n0\tm\t4\t3\t0\t0\t9\t2\t3\n");
  CHECK(input_error([&] { io::read_movingai_scen(p); }).find("outside the map") != std::string::npos);
  write_text(p, "version 1\n0\tm\t4\t3\t0\n");
  CHECK(input_error([&] { io::read_movingai_scen(p); }).find("line 2") != std::string::npos);
}

TEST_CASE("map_server and PNG maps round-trip cells, resolution and origin") {
  test::TempDir tmp("mapsrv");
  OccupancyGrid g(5, 3, 0.1, Cell::Free);
  g.origin_m = {-1.25, 2.5};
  g.at(0, 0) = Cell::Occupied;
  g.at(4, 2) = Cell::Occupied;
  g.at(2, 1) = Cell::Unknown;
  const std::string y = tmp.file("m.yaml");
  io::write_map_server(g, y);
  CHECK(std::filesystem::exists(tmp.file("m.pgm")));
  // Picture rows run top-down: iy = 2 is row 0.
  cv::Mat pic = cv::imread(tmp.file("m.pgm"), cv::IMREAD_GRAYSCALE);
  CHECK(int(pic.at<std::uint8_t>(0, 4)) == 0);
  CHECK(int(pic.at<std::uint8_t>(2, 0)) == 0);
  CHECK(int(pic.at<std::uint8_t>(1, 2)) == 205);
  CHECK(int(pic.at<std::uint8_t>(0, 0)) == 254);
  for (const std::string& p : {y, tmp.file("m.pgm")}) {
    const OccupancyGrid r = io::read_map(p);
    CHECK(r.width == 5);
    CHECK(r.height == 3);
    CHECK(r.resolution_m == 0.1);
    CHECK(r.origin_m == g.origin_m);
    CHECK(r.cells == g.cells);
  }
  io::write_map_png(g, tmp.file("m2.png"));
  CHECK(io::read_map(tmp.file("m2.png")).cells == g.cells);
}

TEST_CASE("map_server: negate, thresholds and broken YAML") {
  test::TempDir tmp("mapsrvbad");
  cv::Mat pic(1, 3, CV_8UC1);
  pic.at<std::uint8_t>(0, 0) = 0;
  pic.at<std::uint8_t>(0, 1) = 128;
  pic.at<std::uint8_t>(0, 2) = 255;
  cv::imwrite(tmp.file("p.pgm"), pic);
  write_text(tmp.file("n.yaml"), "image: p.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = io::read_map_server(tmp.file("n.yaml"));
  CHECK(g.at(0, 0) == Cell::Free);      // negated: black = 0 = free
  CHECK(g.at(1, 0) == Cell::Unknown);   // 128/255 = 0.50
  CHECK(g.at(2, 0) == Cell::Occupied);
  write_text(tmp.file("a.yaml"), "image: p.pgm\norigin: [0, 0, 0]\n");
  CHECK(input_error([&] { io::read_map_server(tmp.file("a.yaml")); }).find("resolution: missing") !=
        std::string::npos);
  write_text(tmp.file("b.yaml"), "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  CHECK(input_error([&] { io::read_map_server(tmp.file("b.yaml")); }).find("file not found") != std::string::npos);
  write_text(tmp.file("c.yaml"), "image: p.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n");
  CHECK(input_error([&] { io::read_map_server(tmp.file("c.yaml")); }).find("yaw") != std::string::npos);
  write_text(tmp.file("d.yaml"), "image: [p.pgm\n");
  CHECK(input_error([&] { io::read_map_server(tmp.file("d.yaml")); }).find("YAML") != std::string::npos);
  write_text(tmp.file("e.yaml"), "image: p.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  CHECK(input_error([&] { io::read_map_server(tmp.file("e.yaml")); }).find("positive") != std::string::npos);
  write_text(tmp.file("t.pgm"), "P5\n10 10\n255\nabc");  // truncated picture
  write_text(tmp.file("t.yaml"), "image: t.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  CHECK_THROWS_AS(io::read_map_server(tmp.file("t.yaml")), InputError);
  CHECK(input_error([&] { io::read_map(tmp.file("x.bmp")); }).find("unknown map extension") != std::string::npos);
}

TEST_CASE("shared data: MovingAI maps with their scenarios, and the Willow Garage map") {
  const std::string dir = REQUIRE_SHARED_DATA("grid");
  const OccupancyGrid a = io::read_map(dir + "/movingai/dao/arena.map");
  CHECK(a.width == 49);
  CHECK(a.height == 49);
  const auto probs = io::read_movingai_scen(dir + "/movingai/dao/arena.map.scen");
  REQUIRE_FALSE(probs.empty());
  for (const auto& p : probs) {
    CHECK(p.map_width == 49);
    const Eigen::Vector2i s = io::movingai_cell(p.start_x, p.start_y, a.height);
    const Eigen::Vector2i g = io::movingai_cell(p.goal_x, p.goal_y, a.height);
    CHECK(a.at(s.x(), s.y()) == Cell::Free);
    CHECK(a.at(g.x(), g.y()) == Cell::Free);
  }
  const OccupancyGrid w = io::read_map(dir + "/ros-maps/willow-2010-02-18-0.10.yaml");
  CHECK(w.width == 566);
  CHECK(w.height == 608);
  CHECK(w.resolution_m == doctest::Approx(0.1));
  CHECK(w.count(Cell::Occupied) > 0);
  CHECK(w.count(Cell::Free) > 0);
}
