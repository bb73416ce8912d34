#include "io/log_hdf5.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "io/h5_file.hpp"

// Layout: see LOG_SCHEMA.md. Variable-length things (beams of a scan, bytes
// of an image, legs of a label) are flattened into one 1-D dataset with
// per-item offset/count datasets, so item k is one hyperslab read and h5py
// users slice `ranges_m[off[k]:off[k]+n[k]]`.

namespace tagalong::io {
namespace {

using u64 = std::uint64_t;

// Numbers compress well with byte shuffle + deflate; level 4 is close to the
// best ratio at a fraction of level 9's time.
const h5::WriteOptions kPacked{{}, 4, true};
// The per-beam datasets are read in blocks while streaming: 16k-element
// chunks (64 kB of floats) keep HDF5's chunk buffers below glibc's mmap
// threshold, so decompressing a chunk costs no page faults. No shuffle:
// on freiburg-079's ranges (decimal readings) deflate alone gives a smaller
// dataset (1.99 vs 3.25 MB) that inflates in 60 % of the time.
const h5::WriteOptions kBeams{{16384}, 4, false};
// JPEG/PNG bytes are compressed already: deflate would cost time for ~1 %,
// so image bytes are chunked (1 MiB, so a frame is one or two chunk reads)
// but not deflated.
const h5::WriteOptions kBytes{{1u << 20}, 0, false};

const char* const kSchemaAttr = "tagalong_log_schema";

// ---------------------------------------------------------------- writing --

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

void write_poses(h5::File& f, const std::string& name, const std::vector<Pose2>& poses) {
  std::vector<double> d;
  d.reserve(poses.size() * 3);
  for (const auto& p : poses) d.insert(d.end(), {p.x_m, p.y_m, p.theta_rad});
  f.write(name, d, {u64(poses.size()), 3}, kPacked);
}

// A raw-pixel frame becomes PNG (lossless) so that a 10-minute camera log
// stays small; JPEG/PNG bytes are stored as given.
CameraFrame encoded(const CameraFrame& in) {
  if (in.encoding == "jpeg" || in.encoding == "png") return in;
  int type = 0;
  if (in.encoding == "bgr8" || in.encoding == "rgb8") type = CV_8UC3;
  else if (in.encoding == "mono8") type = CV_8UC1;
  else throw RuntimeError("write_log_hdf5: unknown image encoding '" + in.encoding + "'");
  const std::size_t need = std::size_t(in.width_px) * std::size_t(in.height_px) * (type == CV_8UC3 ? 3 : 1);
  if (in.width_px <= 0 || in.height_px <= 0 || in.data.size() != need)
    throw RuntimeError("write_log_hdf5: raw frame of " + std::to_string(in.data.size()) + " bytes does not match " +
                       std::to_string(in.width_px) + "x" + std::to_string(in.height_px) + " " + in.encoding);
  cv::Mat m(in.height_px, in.width_px, type, const_cast<std::uint8_t*>(in.data.data()));
  cv::Mat bgr;
  if (in.encoding == "rgb8") cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else bgr = m;
  CameraFrame out = in;
  out.encoding = "png";
  out.data.clear();
  cv::imencode(".png", bgr, out.data);
  return out;
}

void write_scans(h5::File& f, const Log& log) {
  const std::size_t n = log.scans.size();
  std::vector<double> stamp(n), mount(n * 4);
  std::vector<float> amin(n), ainc(n), rmin(n), rmax(n), ranges;
  std::vector<u64> off(n);
  std::vector<std::uint32_t> count(n);
  std::vector<std::uint8_t> valid;
  for (std::size_t k = 0; k < n; ++k) {
    const LaserScan& s = log.scans[k];
    stamp[k] = s.stamp_s;
    amin[k] = s.angle_min_rad;
    ainc[k] = s.angle_increment_rad;
    rmin[k] = s.range_min_m;
    rmax[k] = s.range_max_m;
    mount[4 * k + 0] = s.mount.x_m;
    mount[4 * k + 1] = s.mount.y_m;
    mount[4 * k + 2] = s.mount.theta_rad;
    mount[4 * k + 3] = s.mount_height_m;
    off[k] = ranges.size();
    count[k] = std::uint32_t(s.ranges_m.size());
    ranges.insert(ranges.end(), s.ranges_m.begin(), s.ranges_m.end());
    if (s.valid.size() == s.ranges_m.size()) {
      valid.insert(valid.end(), s.valid.begin(), s.valid.end());
    } else {  // not sanitized yet: do it now rather than store a lie
      LaserScan c = s;
      c.sanitize();
      valid.insert(valid.end(), c.valid.begin(), c.valid.end());
    }
  }
  f.create_group("/scan");
  f.write("/scan/stamp_s", stamp, kPacked);
  f.write("/scan/angle_min_rad", amin, kPacked);
  f.write("/scan/angle_increment_rad", ainc, kPacked);
  f.write("/scan/range_min_m", rmin, kPacked);
  f.write("/scan/range_max_m", rmax, kPacked);
  f.write("/scan/mount", mount, {u64(n), 4}, kPacked);
  f.write("/scan/beam_offset", off, kPacked);
  f.write("/scan/beam_count", count, kPacked);
  f.write("/scan/ranges_m", ranges, kBeams);
  f.write("/scan/valid", valid, kBeams);
  if (!log.scan_odometry.empty()) {
    if (log.scan_odometry.size() != n) throw RuntimeError("write_log_hdf5: scan_odometry is not one per scan");
    write_poses(f, "/scan/odometry", log.scan_odometry);
  }
  if (!log.reference_poses.empty()) {
    if (log.reference_poses.size() != n) throw RuntimeError("write_log_hdf5: reference_poses is not one per scan");
    write_poses(f, "/scan/reference", log.reference_poses);
  }
}

void write_odometry(h5::File& f, const Log& log) {
  const std::size_t m = log.odometry.size();
  std::vector<double> stamp(m), pose(3 * m), twist(2 * m);
  for (std::size_t i = 0; i < m; ++i) {
    const auto& o = log.odometry[i];
    stamp[i] = o.stamp_s;
    pose[3 * i] = o.pose.x_m;
    pose[3 * i + 1] = o.pose.y_m;
    pose[3 * i + 2] = o.pose.theta_rad;
    twist[2 * i] = o.v_mps;
    twist[2 * i + 1] = o.w_radps;
  }
  f.create_group("/odom");
  f.write("/odom/stamp_s", stamp, kPacked);
  f.write("/odom/pose", pose, {u64(m), 3}, kPacked);
  f.write("/odom/twist", twist, {u64(m), 2}, kPacked);
}

void write_camera(h5::File& f, const Log& log) {
  const std::size_t m = log.frames.size();
  std::vector<double> stamp(m);
  std::vector<u64> off(m), len(m);
  std::vector<std::int32_t> w(m), h(m);
  std::vector<std::uint8_t> enc(m), bytes;
  const std::vector<std::string> names = {"jpeg", "png"};
  for (std::size_t i = 0; i < m; ++i) {
    const CameraFrame c = encoded(log.frames[i]);
    stamp[i] = c.stamp_s;
    off[i] = bytes.size();
    len[i] = c.data.size();
    w[i] = c.width_px;
    h[i] = c.height_px;
    enc[i] = c.encoding == "png" ? 1 : 0;
    bytes.insert(bytes.end(), c.data.begin(), c.data.end());
  }
  f.create_group("/camera");
  f.write("/camera/stamp_s", stamp, kPacked);
  f.write("/camera/byte_offset", off, kPacked);
  f.write("/camera/byte_length", len, kPacked);
  f.write("/camera/width_px", w, kPacked);
  f.write("/camera/height_px", h, kPacked);
  f.write("/camera/encoding", enc, kPacked);
  f.write("/camera/data", bytes, kBytes);
  f.set_attr("/camera", "encoding_names", std::string("jpeg,png"));
  if (log.camera) {
    const auto& k = log.camera->intrinsics();
    const auto& mt = log.camera->mount();
    f.set_attr("/camera", "intrinsics",
               std::vector<double>{double(k.width_px), double(k.height_px), k.fx_px, k.fy_px, k.cx_px, k.cy_px});
    f.set_attr("/camera", "mount", std::vector<double>{mt.x_m, mt.y_m, mt.z_m, mt.yaw_rad, mt.pitch_rad, mt.roll_rad});
  }
}

constexpr std::size_t kPersonCols = 12;

void push_person(std::vector<double>& rows, std::size_t scan, const PersonState& p, bool target) {
  rows.insert(rows.end(), {double(scan), double(p.id), double(target), p.x_m, p.y_m, p.vx_mps, p.vy_mps,
                           double(p.box_x_px), double(p.box_y_px), double(p.box_w_px), double(p.box_h_px),
                           double(p.visible_fraction)});
}

void write_truth(h5::File& f, const Log& log) {
  const std::size_t n = log.truth.size();
  if (n != log.scans.size()) throw RuntimeError("write_log_hdf5: truth is not one per scan");
  std::vector<double> stamp(n), robot(3 * n), people;
  std::vector<std::uint8_t> other(n);
  std::vector<std::int16_t> owner;
  bool any_owner = false;
  for (const auto& t : log.truth) any_owner = any_owner || !t.beam_owner.empty();
  for (std::size_t k = 0; k < n; ++k) {
    const TruthFrame& t = log.truth[k];
    stamp[k] = t.stamp_s;
    robot[3 * k] = t.robot_world.x_m;
    robot[3 * k + 1] = t.robot_world.y_m;
    robot[3 * k + 2] = t.robot_world.theta_rad;
    other[k] = t.other_in_view ? 1 : 0;
    if (t.target) push_person(people, k, *t.target, true);
    for (const auto& p : t.others) push_person(people, k, p, false);
    if (any_owner) {
      const std::size_t beams = log.scans[k].ranges_m.size();
      if (!t.beam_owner.empty() && t.beam_owner.size() != beams)
        throw RuntimeError("write_log_hdf5: truth " + std::to_string(k) + " beam_owner has " +
                           std::to_string(t.beam_owner.size()) + " entries for " + std::to_string(beams) + " beams");
      if (t.beam_owner.empty()) owner.insert(owner.end(), beams, std::int16_t(-1));
      else owner.insert(owner.end(), t.beam_owner.begin(), t.beam_owner.end());
    }
  }
  f.create_group("/truth");
  f.write("/truth/stamp_s", stamp, kPacked);
  f.write("/truth/robot_world", robot, {u64(n), 3}, kPacked);
  f.write("/truth/other_in_view", other, kPacked);
  f.write("/truth/people", people, {u64(people.size() / kPersonCols), u64(kPersonCols)}, kPacked);
  f.set_attr("/truth/people", "columns",
             std::string("scan,id,is_target,x_m,y_m,vx_mps,vy_mps,box_x_px,box_y_px,box_w_px,box_h_px,"
                         "visible_fraction"));
  if (any_owner) f.write("/truth/beam_owner", owner, kBeams);
}

void write_legs(h5::File& f, const Log& log) {
  const std::size_t n = log.legs.size();
  std::vector<double> stamp(n), xy;
  std::vector<u64> off(n);
  std::vector<std::uint32_t> count(n);
  for (std::size_t i = 0; i < n; ++i) {
    stamp[i] = log.legs[i].stamp_s;
    off[i] = xy.size() / 2;
    count[i] = std::uint32_t(log.legs[i].legs_m.size());
    for (const auto& p : log.legs[i].legs_m) xy.insert(xy.end(), {p.x(), p.y()});
  }
  f.create_group("/legs");
  f.write("/legs/stamp_s", stamp, kPacked);
  f.write("/legs/leg_offset", off, kPacked);
  f.write("/legs/leg_count", count, kPacked);
  f.write("/legs/xy_m", xy, {u64(xy.size() / 2), 2}, kPacked);
}

// ---------------------------------------------------------------- reading --

void check_schema(const h5::File& f) {
  if (!f.has_attr("/", kSchemaAttr))
    throw InputError(f.path(), std::string("/@") + kSchemaAttr, "missing: not a tagalong HDF5 log");
  const std::int64_t v = f.attr_int("/", kSchemaAttr);
  if (v != kLogSchemaVersion)
    throw InputError(f.path(), std::string("/@") + kSchemaAttr,
                     "schema version " + std::to_string(v) + ", this reader knows " + std::to_string(kLogSchemaVersion));
}

LogInfo read_info(const h5::File& f) {
  LogInfo info;
  auto str = [&](const char* name) { return f.has_attr("/", name) ? f.attr_string("/", name) : std::string(); };
  info.format = str("format");
  info.source_path = str("source_path");
  info.name = str("name");
  if (f.has_attr("/", "non_monotonic_stamps")) info.non_monotonic_stamps = std::size_t(f.attr_int("/", "non_monotonic_stamps"));
  if (f.has_attr("/", "invalid_beams")) info.invalid_beams = std::size_t(f.attr_int("/", "invalid_beams"));
  info.warnings = split_lines(str("warnings"));
  if (f.has_attr("/", "attribute_keys")) {
    for (const auto& k : split_lines(f.attr_string("/", "attribute_keys")))
      info.attributes[k] = f.attr_string("/", "attr." + k);
  }
  return info;
}

std::optional<CameraModel> read_camera_model(const h5::File& f) {
  if (!f.has_attr("/camera", "intrinsics")) return std::nullopt;
  const auto k = f.attr_doubles("/camera", "intrinsics");
  const auto m = f.attr_doubles("/camera", "mount");
  if (k.size() != 6) throw InputError(f.path(), "/camera@intrinsics", "expected 6 numbers, found " + std::to_string(k.size()));
  if (m.size() != 6) throw InputError(f.path(), "/camera@mount", "expected 6 numbers, found " + std::to_string(m.size()));
  CameraIntrinsics in;
  in.width_px = int(k[0]);
  in.height_px = int(k[1]);
  in.fx_px = k[2];
  in.fy_px = k[3];
  in.cx_px = k[4];
  in.cy_px = k[5];
  return CameraModel(in, CameraMount{m[0], m[1], m[2], m[3], m[4], m[5]});
}

template <typename T>
std::vector<T> read_n(const h5::File& f, const std::string& name, std::size_t n, std::size_t cols = 1) {
  std::vector<T> v = f.read<T>(name);
  if (v.size() != n * cols)
    throw InputError(f.path(), name,
                     "has " + std::to_string(v.size()) + " values, expected " + std::to_string(n * cols));
  return v;
}

std::vector<Pose2> to_poses(const std::vector<double>& d) {
  std::vector<Pose2> out(d.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Pose2(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

// Per-scan metadata (small: a few numbers per scan) is read whole when the
// file is opened; ranges, validity and beam owners are read in blocks.
struct ScanIndex {
  std::size_t n = 0;
  u64 total_beams = 0;
  std::vector<double> stamp, mount;
  std::vector<float> amin, ainc, rmin, rmax;
  std::vector<u64> off;
  std::vector<std::uint32_t> count;
  std::vector<Pose2> odometry, reference;
  bool has_owner = false;
};

ScanIndex read_scan_index(const h5::File& f) {
  ScanIndex s;
  s.stamp = f.read<double>("/scan/stamp_s");
  s.n = s.stamp.size();
  s.amin = read_n<float>(f, "/scan/angle_min_rad", s.n);
  s.ainc = read_n<float>(f, "/scan/angle_increment_rad", s.n);
  s.rmin = read_n<float>(f, "/scan/range_min_m", s.n);
  s.rmax = read_n<float>(f, "/scan/range_max_m", s.n);
  s.mount = read_n<double>(f, "/scan/mount", s.n, 4);
  s.off = read_n<u64>(f, "/scan/beam_offset", s.n);
  s.count = read_n<std::uint32_t>(f, "/scan/beam_count", s.n);
  const auto rshape = f.shape("/scan/ranges_m");
  const auto vshape = f.shape("/scan/valid");
  if (rshape.size() != 1) throw InputError(f.path(), "/scan/ranges_m", "expected a 1-D dataset");
  s.total_beams = rshape[0];
  if (vshape != rshape)
    throw InputError(f.path(), "/scan/valid", "has " + std::to_string(vshape.empty() ? 0 : vshape[0]) +
                                                  " entries for " + std::to_string(s.total_beams) + " ranges");
  for (std::size_t k = 0; k < s.n; ++k) {
    if (s.off[k] > s.total_beams || s.count[k] > s.total_beams - s.off[k])
      throw InputError(f.path(), "/scan/beam_offset",
                       "scan " + std::to_string(k) + " beams " + std::to_string(s.off[k]) + "+" +
                           std::to_string(s.count[k]) + " beyond the " + std::to_string(s.total_beams) + " ranges");
  }
  if (f.exists("/scan/odometry")) s.odometry = to_poses(read_n<double>(f, "/scan/odometry", s.n, 3));
  if (f.exists("/scan/reference")) s.reference = to_poses(read_n<double>(f, "/scan/reference", s.n, 3));
  s.has_owner = f.exists("/truth/beam_owner");
  if (s.has_owner && f.shape("/truth/beam_owner") != rshape)
    throw InputError(f.path(), "/truth/beam_owner", "is not one entry per range");
  return s;
}

std::vector<OdometrySample> read_odometry(const h5::File& f) {
  std::vector<OdometrySample> out;
  if (!f.exists("/odom")) return out;
  const auto stamp = f.read<double>("/odom/stamp_s");
  const auto pose = read_n<double>(f, "/odom/pose", stamp.size(), 3);
  const auto twist = read_n<double>(f, "/odom/twist", stamp.size(), 2);
  out.resize(stamp.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].stamp_s = stamp[i];
    out[i].pose = Pose2(pose[3 * i], pose[3 * i + 1], pose[3 * i + 2]);
    out[i].v_mps = twist[2 * i];
    out[i].w_radps = twist[2 * i + 1];
  }
  return out;
}

struct CameraIndex {
  std::vector<double> stamp;
  std::vector<u64> off, len;
  std::vector<std::int32_t> w, h;
  std::vector<std::uint8_t> enc;
};

CameraIndex read_camera_index(const h5::File& f) {
  CameraIndex c;
  if (!f.exists("/camera")) return c;
  c.stamp = f.read<double>("/camera/stamp_s");
  const std::size_t m = c.stamp.size();
  c.off = read_n<u64>(f, "/camera/byte_offset", m);
  c.len = read_n<u64>(f, "/camera/byte_length", m);
  c.w = read_n<std::int32_t>(f, "/camera/width_px", m);
  c.h = read_n<std::int32_t>(f, "/camera/height_px", m);
  c.enc = read_n<std::uint8_t>(f, "/camera/encoding", m);
  const auto shape = f.shape("/camera/data");
  if (shape.size() != 1) throw InputError(f.path(), "/camera/data", "expected a 1-D dataset");
  for (std::size_t i = 0; i < m; ++i) {
    if (c.off[i] > shape[0] || c.len[i] > shape[0] - c.off[i])
      throw InputError(f.path(), "/camera/byte_offset", "frame " + std::to_string(i) + " lies beyond the data");
    if (c.enc[i] > 1) throw InputError(f.path(), "/camera/encoding", "frame " + std::to_string(i) + ": unknown code");
  }
  return c;
}

CameraFrame read_frame(const h5::File& f, const CameraIndex& c, std::size_t i) {
  CameraFrame out;
  out.stamp_s = c.stamp[i];
  out.encoding = c.enc[i] == 1 ? "png" : "jpeg";
  out.width_px = c.w[i];
  out.height_px = c.h[i];
  if (c.len[i] > 0) out.data = f.read_rows<std::uint8_t>("/camera/data", c.off[i], c.len[i]);
  return out;
}

struct TruthIndex {
  bool present = false;
  std::vector<double> stamp, robot, people;
  std::vector<std::uint8_t> other;
  std::vector<std::size_t> people_begin;  // per scan, into people rows; size n+1
};

TruthIndex read_truth_index(const h5::File& f, std::size_t n) {
  TruthIndex t;
  if (!f.exists("/truth")) return t;
  t.present = true;
  t.stamp = read_n<double>(f, "/truth/stamp_s", n);
  t.robot = read_n<double>(f, "/truth/robot_world", n, 3);
  t.other = read_n<std::uint8_t>(f, "/truth/other_in_view", n);
  t.people = f.read<double>("/truth/people");
  if (t.people.size() % kPersonCols != 0)
    throw InputError(f.path(), "/truth/people", "expected " + std::to_string(kPersonCols) + " columns");
  const std::size_t rows = t.people.size() / kPersonCols;
  t.people_begin.assign(n + 1, rows);
  std::size_t r = 0;
  for (std::size_t k = 0; k <= n; ++k) {
    while (r < rows && t.people[r * kPersonCols] < double(k)) ++r;
    t.people_begin[k] = r;
  }
  for (std::size_t i = 0; i < rows; ++i) {
    const double s = t.people[i * kPersonCols];
    if (!(s >= 0 && s < double(n)) || (i > 0 && s < t.people[(i - 1) * kPersonCols]))
      throw InputError(f.path(), "/truth/people", "row " + std::to_string(i) + ": scan index out of order or range");
  }
  return t;
}

TruthFrame truth_frame(const TruthIndex& t, std::size_t k) {
  TruthFrame out;
  out.stamp_s = t.stamp[k];
  out.robot_world = Pose2(t.robot[3 * k], t.robot[3 * k + 1], t.robot[3 * k + 2]);
  out.other_in_view = t.other[k] != 0;
  for (std::size_t r = t.people_begin[k]; r < t.people_begin[k + 1]; ++r) {
    const double* p = &t.people[r * kPersonCols];
    PersonState s;
    s.id = int(p[1]);
    s.x_m = p[3];
    s.y_m = p[4];
    s.vx_mps = p[5];
    s.vy_mps = p[6];
    s.box_x_px = float(p[7]);
    s.box_y_px = float(p[8]);
    s.box_w_px = float(p[9]);
    s.box_h_px = float(p[10]);
    s.visible_fraction = float(p[11]);
    if (p[2] != 0 && !out.target) out.target = s;
    else out.others.push_back(s);
  }
  return out;
}

std::vector<LegLabels> read_legs(const h5::File& f) {
  std::vector<LegLabels> out;
  if (!f.exists("/legs")) return out;
  const auto stamp = f.read<double>("/legs/stamp_s");
  const auto off = read_n<u64>(f, "/legs/leg_offset", stamp.size());
  const auto count = read_n<std::uint32_t>(f, "/legs/leg_count", stamp.size());
  const auto xy = f.read<double>("/legs/xy_m");
  const std::size_t rows = xy.size() / 2;
  out.resize(stamp.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (off[i] > rows || count[i] > rows - off[i])
      throw InputError(f.path(), "/legs/leg_offset", "label " + std::to_string(i) + " lies beyond /legs/xy_m");
    out[i].stamp_s = stamp[i];
    for (std::size_t j = 0; j < count[i]; ++j)
      out[i].legs_m.emplace_back(xy[2 * (off[i] + j)], xy[2 * (off[i] + j) + 1]);
  }
  return out;
}

class Hdf5LogSource : public LogSource {
 public:
  explicit Hdf5LogSource(const std::string& path) : f_(h5::File::open(path)) {
    check_schema(f_);
    info_ = read_info(f_);
    camera_ = read_camera_model(f_);
    scans_ = read_scan_index(f_);
    odom_ = read_odometry(f_);
    cams_ = read_camera_index(f_);
    truth_ = read_truth_index(f_, scans_.n);
    legs_ = read_legs(f_);
    for (const auto& l : legs_) leg_stamps_.push_back(l.stamp_s);
  }
  const LogInfo& info() const override { return info_; }
  std::optional<CameraModel> camera() const override { return camera_; }
  std::size_t size() const override { return scans_.n; }
  bool has_scan_odometry() const { return !scans_.odometry.empty(); }
  bool has_reference() const { return !scans_.reference.empty(); }

  bool next(LogFrame& out) override {
    if (k_ >= scans_.n) return false;
    if (k_ >= block_end_) load_block();
    const std::size_t k = k_;
    out.index = k;
    LaserScan& s = out.scan;
    s.stamp_s = scans_.stamp[k];
    s.angle_min_rad = scans_.amin[k];
    s.angle_increment_rad = scans_.ainc[k];
    s.range_min_m = scans_.rmin[k];
    s.range_max_m = scans_.rmax[k];
    s.mount = Pose2(scans_.mount[4 * k], scans_.mount[4 * k + 1], scans_.mount[4 * k + 2]);
    s.mount_height_m = scans_.mount[4 * k + 3];
    const std::size_t b = std::size_t(scans_.off[k] - block_beam0_), e = b + scans_.count[k];
    s.ranges_m.assign(ranges_.begin() + long(b), ranges_.begin() + long(e));
    s.valid.assign(valid_.begin() + long(b), valid_.begin() + long(e));
    if (k < scans_.odometry.size()) out.odometry = scans_.odometry[k];
    else out.odometry = interpolate_odometry(odom_, s.stamp_s);
    if (k < scans_.reference.size()) out.reference = scans_.reference[k];
    else out.reference.reset();
    const long fi = latest_at_or_before(cams_.stamp, s.stamp_s);
    if (fi < 0) {
      out.image.reset();
    } else if (!out.image || image_index_ != fi) {
      // Consecutive scans share a frame: read its bytes once per change.
      out.image = read_frame(f_, cams_, std::size_t(fi));
      image_index_ = fi;
    }
    if (truth_.present) {
      out.truth = truth_frame(truth_, k);
      if (scans_.has_owner) out.truth->beam_owner.assign(owner_.begin() + long(b), owner_.begin() + long(e));
    } else {
      out.truth.reset();
    }
    const long li = latest_at_or_before(leg_stamps_, s.stamp_s);
    if (li >= 0 && leg_stamps_[std::size_t(li)] == s.stamp_s) out.legs = legs_[std::size_t(li)];
    else out.legs.reset();
    ++k_;
    return true;
  }

 private:
  // Reads the beams of the next kBlock scans with one hyperslab per dataset:
  // per-scan HDF5 calls would cost more than the copy itself. 512 scans of
  // 360 beams are ~0.7 MB, a few chunks, and stay in cache while served.
  void load_block() {
    static constexpr std::size_t kBlock = 512;
    const std::size_t end = std::min(scans_.n, k_ + kBlock);
    u64 lo = scans_.total_beams, hi = 0;
    for (std::size_t k = k_; k < end; ++k) {
      lo = std::min(lo, scans_.off[k]);
      hi = std::max(hi, scans_.off[k] + scans_.count[k]);
    }
    if (hi <= lo) {
      lo = hi = 0;
      ranges_.clear();
      valid_.clear();
      owner_.clear();
    } else {
      f_.read_rows_into("/scan/ranges_m", lo, hi - lo, ranges_);
      f_.read_rows_into("/scan/valid", lo, hi - lo, valid_);
      if (scans_.has_owner) f_.read_rows_into("/truth/beam_owner", lo, hi - lo, owner_);
    }
    block_beam0_ = lo;
    block_end_ = end;
  }

  h5::File f_;
  LogInfo info_;
  std::optional<CameraModel> camera_;
  ScanIndex scans_;
  std::vector<OdometrySample> odom_;
  CameraIndex cams_;
  TruthIndex truth_;
  std::vector<LegLabels> legs_;
  std::vector<double> leg_stamps_;
  std::size_t k_ = 0, block_end_ = 0;
  u64 block_beam0_ = 0;
  std::vector<float> ranges_;
  std::vector<std::uint8_t> valid_;
  std::vector<std::int16_t> owner_;
  long image_index_ = -1;
};

}  // namespace

void write_log_hdf5(const Log& log, const std::string& path) {
  // Written to a temporary name and renamed, so that a crash never leaves a
  // half-written file under the final name.
  const std::string tmp = path + ".part";
  try {
    auto f = h5::File::create(tmp);
    f.set_attr("/", kSchemaAttr, std::int64_t(kLogSchemaVersion));
    f.set_attr("/", "format", log.info.format);
    f.set_attr("/", "source_path", log.info.source_path);
    f.set_attr("/", "name", log.info.name);
    f.set_attr("/", "non_monotonic_stamps", std::int64_t(log.info.non_monotonic_stamps));
    f.set_attr("/", "invalid_beams", std::int64_t(log.info.invalid_beams));
    f.set_attr("/", "warnings", join_lines(log.info.warnings));
    std::vector<std::string> keys;
    for (const auto& [k, v] : log.info.attributes) {
      if (k.find('\n') != std::string::npos) throw RuntimeError("write_log_hdf5: attribute key with a newline");
      keys.push_back(k);
      f.set_attr("/", "attr." + k, v);
    }
    f.set_attr("/", "attribute_keys", join_lines(keys));
    write_scans(f, log);
    write_odometry(f, log);
    if (!log.frames.empty() || log.camera) write_camera(f, log);
    if (!log.truth.empty()) write_truth(f, log);
    if (!log.legs.empty()) write_legs(f, log);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

std::unique_ptr<LogSource> open_log_hdf5(const std::string& path) { return std::make_unique<Hdf5LogSource>(path); }

Log read_log_hdf5(const std::string& path) {
  Log log;
  {
    // The non-frame parts come straight from the file; the frames through
    // the same source that streaming users get, so both paths agree.
    auto f = h5::File::open(path);
    check_schema(f);
    log.odometry = read_odometry(f);
    const CameraIndex c = read_camera_index(f);
    for (std::size_t i = 0; i < c.stamp.size(); ++i) log.frames.push_back(read_frame(f, c, i));
    log.legs = read_legs(f);
  }
  Hdf5LogSource src(path);
  log.info = src.info();
  log.camera = src.camera();
  log.scans.reserve(src.size());
  const bool has_odom = src.has_scan_odometry(), has_ref = src.has_reference();
  LogFrame fr;
  while (src.next(fr)) {
    log.scans.push_back(fr.scan);
    if (has_odom) log.scan_odometry.push_back(*fr.odometry);
    if (has_ref) log.reference_poses.push_back(*fr.reference);
    if (fr.truth) log.truth.push_back(*fr.truth);
  }
  return log;
}

}  // namespace tagalong::io
