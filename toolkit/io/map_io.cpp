#include "io/map_io.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "core/error.hpp"

namespace tagalong::io {
namespace fs = std::filesystem;
namespace {

std::ifstream open_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", fs::exists(path) ? "cannot open" : "file not found");
  return in;
}

// Strips a trailing '\r' (files written on Windows).
void chomp(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

// Largest map we accept: a guard against a header that asks for terabytes.
constexpr long kMaxCells = 1L << 28;

// map_server greys (map_saver's choice): free 254, occupied 0, unknown 205.
constexpr std::uint8_t kFreeGrey = 254, kOccupiedGrey = 0, kUnknownGrey = 205;

cv::Mat grid_to_picture(const OccupancyGrid& g) {
  cv::Mat img(g.height, g.width, CV_8UC1);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Cell c = g.at(ix, iy);
      img.at<std::uint8_t>(g.height - 1 - iy, ix) =
          c == Cell::Free ? kFreeGrey : c == Cell::Occupied ? kOccupiedGrey : kUnknownGrey;
    }
  return img;
}

struct Thresholds {
  double occupied = 0.65, free = 0.196;
  bool negate = false;
};

// Trinary interpretation as in map_server: p = (255 - v) / 255 (or v / 255
// when negated); p > occupied_thresh occupied, p < free_thresh free, else
// unknown.
OccupancyGrid picture_to_grid(const cv::Mat& img, double resolution_m, const Thresholds& t) {
  OccupancyGrid g(img.cols, img.rows, resolution_m);
  for (int r = 0; r < img.rows; ++r)
    for (int ix = 0; ix < img.cols; ++ix) {
      const double v = img.at<std::uint8_t>(r, ix);
      const double p = t.negate ? v / 255.0 : (255.0 - v) / 255.0;
      g.at(ix, img.rows - 1 - r) = p > t.occupied ? Cell::Occupied : p < t.free ? Cell::Free : Cell::Unknown;
    }
  return g;
}

cv::Mat read_grey(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, "", "file not found");
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw InputError(path, "", "cannot decode the picture (truncated or not an image?)");
  return img;
}

}  // namespace

OccupancyGrid read_movingai_map(const std::string& path) {
  auto in = open_text(path);
  std::string line;
  long width = -1, height = -1;
  int lineno = 0;
  // Header: "type X", "height H", "width W" in any order, then "map".
  for (;;) {
    if (!std::getline(in, line)) throw InputError(path, "map", "missing the 'map' line that starts the grid");
    ++lineno;
    chomp(line);
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key.empty()) continue;
    if (key == "map") break;
    if (key == "type") continue;
    if (key == "height" || key == "width") {
      long v = -1;
      if (!(ls >> v) || v <= 0) throw InputError(path, key, "line " + std::to_string(lineno) + ": not a positive number");
      (key == "height" ? height : width) = v;
      continue;
    }
    throw InputError(path, "line " + std::to_string(lineno), "unknown header key '" + key + "'");
  }
  if (width <= 0) throw InputError(path, "width", "missing");
  if (height <= 0) throw InputError(path, "height", "missing");
  if (width * height > kMaxCells) throw InputError(path, "width", "map of " + std::to_string(width) + "x" +
                                                                      std::to_string(height) + " cells is too large");
  OccupancyGrid g(int(width), int(height), 1.0, Cell::Free);
  for (long r = 0; r < height; ++r) {
    if (!std::getline(in, line))
      throw InputError(path, "map", "has " + std::to_string(r) + " rows, header says " + std::to_string(height));
    ++lineno;
    chomp(line);
    if (long(line.size()) != width)
      throw InputError(path, "line " + std::to_string(lineno),
                       "row of " + std::to_string(line.size()) + " cells, header says " + std::to_string(width));
    for (long x = 0; x < width; ++x) {
      const char c = line[std::size_t(x)];
      Cell cell;
      switch (c) {
        case '.': case 'G': case 'S': cell = Cell::Free; break;
        case '@': case 'O': case 'T': case 'W': cell = Cell::Occupied; break;
        default: {
          const std::string shown = std::isprint(static_cast<unsigned char>(c))
                                        ? std::string("'") + c + "'"
                                        : "byte " + std::to_string(int(static_cast<unsigned char>(c)));
          throw InputError(path, "line " + std::to_string(lineno),
                           "unknown map cell " + shown + " in column " + std::to_string(x + 1));
        }
      }
      g.at(int(x), int(height - 1 - r)) = cell;
    }
  }
  return g;
}

std::vector<MovingAiProblem> read_movingai_scen(const std::string& path) {
  auto in = open_text(path);
  std::vector<MovingAiProblem> out;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    chomp(line);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream ls(line);
    if (!header) {
      std::string key;
      double v = 0;
      if (!(ls >> key >> v) || key != "version")
        throw InputError(path, "version", "line " + std::to_string(lineno) + ": expected 'version 1'");
      if (v != 1.0) throw InputError(path, "version", "version " + std::to_string(v) + ", this reader knows 1");
      header = true;
      continue;
    }
    MovingAiProblem p;
    std::string rest;
    if (!(ls >> p.bucket >> p.map >> p.map_width >> p.map_height >> p.start_x >> p.start_y >> p.goal_x >> p.goal_y >>
          p.optimal_length) ||
        (ls >> rest))
      throw InputError(path, "line " + std::to_string(lineno),
                       "expected 'bucket map width height start_x start_y goal_x goal_y optimal_length'");
    auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < p.map_width && y < p.map_height; };
    if (p.map_width <= 0 || p.map_height <= 0 || !inside(p.start_x, p.start_y) || !inside(p.goal_x, p.goal_y))
      throw InputError(path, "line " + std::to_string(lineno), "start or goal outside the map");
    if (!std::isfinite(p.optimal_length) || p.optimal_length < 0)
      throw InputError(path, "line " + std::to_string(lineno), "optimal_length is not a finite length");
    out.push_back(p);
  }
  if (!header) throw InputError(path, "version", "empty file: expected 'version 1'");
  return out;
}

OccupancyGrid read_map_server(const std::string& yaml_path) {
  if (!fs::exists(yaml_path)) throw InputError(yaml_path, "", "file not found");
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, "", std::string("not valid YAML: ") + e.what());
  }
  if (!y.IsMap()) throw InputError(yaml_path, "", "expected a map_server YAML mapping");
  auto need = [&](const char* key) {
    if (!y[key]) throw InputError(yaml_path, key, "missing");
    return y[key];
  };
  std::string image;
  double res = 0, yaw = 0;
  Eigen::Vector2d origin;
  Thresholds t;
  try {
    image = need("image").as<std::string>();
    res = need("resolution").as<double>();
    const auto o = need("origin");
    if (!o.IsSequence() || o.size() != 3) throw InputError(yaml_path, "origin", "expected [x, y, yaw]");
    origin = {o[0].as<double>(), o[1].as<double>()};
    yaw = o[2].as<double>();
    if (y["negate"]) t.negate = y["negate"].as<int>() != 0;
    if (y["occupied_thresh"]) t.occupied = y["occupied_thresh"].as<double>();
    if (y["free_thresh"]) t.free = y["free_thresh"].as<double>();
    if (y["mode"] && y["mode"].as<std::string>() != "trinary")
      throw InputError(yaml_path, "mode", "only 'trinary' maps are supported");
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, "", std::string("bad value: ") + e.what());
  }
  if (!(res > 0) || !std::isfinite(res)) throw InputError(yaml_path, "resolution", "must be a positive number");
  if (!origin.allFinite()) throw InputError(yaml_path, "origin", "not finite");
  // The one grid type has no rotation; a rotated map would silently land in
  // the wrong place, so it is refused.
  if (std::abs(yaw) > 1e-9) throw InputError(yaml_path, "origin", "rotated maps (yaw != 0) are not supported");
  if (!(t.free >= 0 && t.free <= t.occupied && t.occupied <= 1))
    throw InputError(yaml_path, "free_thresh", "need 0 <= free_thresh <= occupied_thresh <= 1");
  fs::path img = image;
  if (img.is_relative()) img = fs::path(yaml_path).parent_path() / img;
  OccupancyGrid g = picture_to_grid(read_grey(img.string()), res, t);
  g.origin_m = origin;
  return g;
}

void write_map_server(const OccupancyGrid& grid, const std::string& yaml_path) {
  if (grid.width <= 0 || grid.height <= 0) throw RuntimeError(yaml_path + ": cannot write an empty map");
  fs::path pgm = fs::path(yaml_path).replace_extension(".pgm");
  if (!cv::imwrite(pgm.string(), grid_to_picture(grid)))
    throw RuntimeError(pgm.string() + ": cannot write the map picture");
  std::ofstream out(yaml_path);
  out.precision(17);
  out << "image: " << pgm.filename().string() << "\n"
      << "resolution: " << grid.resolution_m << "\n"
      << "origin: [" << grid.origin_m.x() << ", " << grid.origin_m.y() << ", 0.0]\n"
      << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (!out) throw RuntimeError(yaml_path + ": cannot write");
}

void write_map_png(const OccupancyGrid& grid, const std::string& png_path) {
  if (grid.width <= 0 || grid.height <= 0) throw RuntimeError(png_path + ": cannot write an empty map");
  if (!cv::imwrite(png_path, grid_to_picture(grid))) throw RuntimeError(png_path + ": cannot write the picture");
}

OccupancyGrid read_map(const std::string& path) {
  const fs::path p(path);
  const std::string ext = p.extension().string();
  if (ext == ".map") return read_movingai_map(path);
  if (ext == ".yaml" || ext == ".yml") return read_map_server(path);
  if (ext == ".pgm" || ext == ".png") {
    const fs::path yaml = fs::path(path).replace_extension(".yaml");
    if (fs::exists(yaml)) return read_map_server(yaml.string());
    if (ext == ".pgm") throw InputError(path, "", "a .pgm map needs its .yaml beside it (" + yaml.string() + ")");
    // A bare picture (as write_map_png makes): map_server greys, default
    // resolution, origin 0.
    return picture_to_grid(read_grey(path), OccupancyGrid().resolution_m, Thresholds{});
  }
  throw InputError(path, "", "unknown map extension '" + ext + "' (expected .map, .yaml, .pgm or .png)");
}

}  // namespace tagalong::io
