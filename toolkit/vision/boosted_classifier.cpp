#include "vision/boosted_classifier.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/h5_file.hpp"

namespace tagalong {

namespace {
constexpr const char* kFormatName = "tagalong-boosted-hog";
}

const char* weak_kind_name(WeakKind k) { return k == WeakKind::joint ? "joint" : "single"; }

double BoostedModel::score(const float* d, int n_weak) const {
  const int n = n_weak < 0 ? weak_count() : std::min(n_weak, weak_count());
  double h = 0;
  for (int t = 0; t < n; ++t) h += weak_output_at(t, [d](int k) { return d[k]; });
  return h;
}

double BoostedModel::score_window(const HogLevel& level, int gx, int gy) const {
  if (!level.window_fits(gx, gy))
    throw InputError("", "window", "grid position (" + std::to_string(gx) + ", " + std::to_string(gy) +
                                       ") does not hold a whole window");
  const float* base = level.blocks_data() + level.window_base(gx, gy);
  double h = 0;
  for (int t = 0; t < weak_count(); ++t) h += weak_output_at(t, [&](int d) { return base[level.dimension_offset(d)]; });
  return h;
}

std::vector<float> BoostedModel::score_all_windows(const HogLevel& level) const {
  const cv::Size n = level.window_positions();
  std::vector<float> out(static_cast<std::size_t>(n.area()));
  const std::size_t T = std::size_t(weak_count());
  std::vector<std::size_t> ofs(T), ofs2(joint() ? T : 0);
  for (std::size_t t = 0; t < T; ++t) ofs[t] = level.dimension_offset(feature[t]);
  for (std::size_t t = 0; t < ofs2.size(); ++t) ofs2[t] = level.dimension_offset(feature2[t]);
  for (int gy = 0; gy < n.height; ++gy)
    for (int gx = 0; gx < n.width; ++gx) {
      const float* base = level.blocks_data() + level.window_base(gx, gy);
      double h = 0;
      if (joint())
        for (std::size_t t = 0; t < T; ++t) h += weak_output(int(t), base[ofs[t]], base[ofs2[t]]);
      else
        for (std::size_t t = 0; t < T; ++t) h += weak_output(int(t), base[ofs[t]]);
      out[std::size_t(gy) * n.width + gx] = float(h);
    }
  return out;
}

void BoostedModel::validate(const std::string& file) const {
  hog.validate(file);
  auto bad = [&](const std::string& field, const std::string& what) { throw InputError(file, field, what); };
  if (bins < 2 || bins > 256) bad("bins", "must be in 2..256, got " + std::to_string(bins));
  if (joint() && (joint_bins < 2 || joint_bins > bins || joint_bins > 16))
    bad("weak/joint_bins", "must be in 2..min(bins, 16), got " + std::to_string(joint_bins));
  if (!joint() && joint_bins != 0) bad("weak/joint_bins", "single weak learners have no joint bins");
  const std::size_t n = feature.size();
  if (lo.size() != n || inv_width.size() != n)
    bad("weak/lo", "per-learner arrays differ in length (" + std::to_string(n) + " features, " +
                       std::to_string(lo.size()) + " lo, " + std::to_string(inv_width.size()) + " inv_width)");
  const std::size_t n2 = joint() ? n : 0;
  if (feature2.size() != n2 || lo2.size() != n2 || inv_width2.size() != n2)
    bad("weak/feature2", std::string(weak_kind_name(kind)) + " learners need " + std::to_string(n2) +
                             " second dimensions and edges, got " + std::to_string(feature2.size()) + " / " +
                             std::to_string(lo2.size()) + " / " + std::to_string(inv_width2.size()));
  if (outputs.size() != n * std::size_t(cells()))
    bad("weak/outputs", "expected " + std::to_string(n) + " x " + std::to_string(cells()) + " values, got " +
                            std::to_string(outputs.size()));
  const int dims = hog.descriptor_size();
  auto check_dim = [&](const char* field, std::size_t t, std::int32_t d, float l, float iw) {
    if (d < 0 || d >= dims)
      bad(field, "learner " + std::to_string(t) + " reads dimension " + std::to_string(d) + " of a " +
                     std::to_string(dims) + "-dimensional descriptor");
    if (!std::isfinite(l) || !std::isfinite(iw) || !(iw > 0))
      bad(field, "learner " + std::to_string(t) + " has non-finite or non-positive bin edges");
  };
  for (std::size_t t = 0; t < n; ++t) check_dim("weak/feature", t, feature[t], lo[t], inv_width[t]);
  for (std::size_t t = 0; t < n2; ++t) check_dim("weak/feature2", t, feature2[t], lo2[t], inv_width2[t]);
  for (float v : outputs)
    if (!std::isfinite(v)) bad("weak/outputs", "non-finite weak-learner output");
}

double score_region(const BoostedModel& model, const HogImage& hog, const cv::Rect& region_px) {
  HogImage::Placement pl;
  if (hog.place(region_px, pl)) return model.score_window(hog.levels()[std::size_t(pl.level)], pl.gx, pl.gy);
  return score_region(model, hog.grey(), region_px);
}

double score_region(const BoostedModel& model, const cv::Mat& frame, const cv::Rect& region_px) {
  const std::vector<float> d = hog_descriptor_of_region(frame, region_px, model.hog);
  return model.score(d.data());
}

void save_model(const BoostedModel& m, const std::string& path) {
  m.validate(path);
  // Written under a temporary name and renamed, so a crash never leaves a
  // half-written model under the real name.
  const std::string tmp = path + ".tmp";
  {
    h5::File f = h5::File::create(tmp);
    f.set_attr("/", "format", std::string(kFormatName));
    f.set_attr("/", "format_version", BoostedModel::kFormatVersion);
    const HogParams& p = m.hog;
    f.create_group("/hog");
    f.set_attr("/hog", "window", std::vector<double>{double(p.window.width), double(p.window.height)});
    f.set_attr("/hog", "block", std::vector<double>{double(p.block.width), double(p.block.height)});
    f.set_attr("/hog", "block_stride", std::vector<double>{double(p.block_stride.width), double(p.block_stride.height)});
    f.set_attr("/hog", "cell", std::vector<double>{double(p.cell.width), double(p.cell.height)});
    f.set_attr("/hog", "bins", std::int64_t(p.bins));
    f.set_attr("/hog", "l2hys_clip", p.l2hys_clip);
    f.set_attr("/hog", "win_sigma", p.win_sigma);
    f.set_attr("/hog", "gamma_correction", std::int64_t(p.gamma_correction));
    f.set_attr("/hog", "signed_gradient", std::int64_t(p.signed_gradient));
    f.set_attr("/hog", "descriptor_size", std::int64_t(p.descriptor_size()));
    f.create_group("/weak");
    f.set_attr("/weak", "count", std::int64_t(m.weak_count()));
    f.set_attr("/weak", "kind", std::string(weak_kind_name(m.kind)));
    f.set_attr("/weak", "bins", std::int64_t(m.bins));
    f.set_attr("/weak", "joint_bins", std::int64_t(m.joint_bins));
    f.write("/weak/feature", m.feature);
    f.write("/weak/lo", m.lo);
    f.write("/weak/inv_width", m.inv_width);
    if (m.joint()) {
      f.write("/weak/feature2", m.feature2);
      f.write("/weak/lo2", m.lo2);
      f.write("/weak/inv_width2", m.inv_width2);
    }
    f.write("/weak/outputs", m.outputs, {std::uint64_t(m.weak_count()), std::uint64_t(m.cells())});
    f.create_group("/training");
    f.set_attr("/training", "digest", m.training_digest);
    f.set_attr("/training", "samples", m.training_samples);
    // Metric names joined by ',' beside their values (the HDF5 layer has no
    // attribute listing).
    std::string names;
    std::vector<double> values;
    for (const auto& [k, v] : m.metrics) {
      names += (names.empty() ? "" : ",") + k;
      values.push_back(v);
    }
    f.set_attr("/training", "metric_names", names);
    f.set_attr("/training", "metric_values", values);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RuntimeError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

BoostedModel load_model(const std::string& path, const HogParams* expected) {
  h5::File f = h5::File::open(path);
  auto bad = [&](const std::string& field, const std::string& what) { throw InputError(path, field, what); };
  if (!f.has_attr("/", "format") || f.attr_string("/", "format") != kFormatName)
    bad("format", std::string("not a ") + kFormatName + " model file");
  const std::int64_t version = f.has_attr("/", "format_version") ? f.attr_int("/", "format_version") : -1;
  if (version != BoostedModel::kFormatVersion)
    bad("format_version", "version " + std::to_string(version) + ", this build reads version " +
                              std::to_string(BoostedModel::kFormatVersion));
  BoostedModel m;
  auto size_attr = [&](const char* name) {
    const std::vector<double> v = f.attr_doubles("/hog", name);
    if (v.size() != 2) bad(std::string("hog/") + name, "expected [width, height]");
    return cv::Size(int(v[0]), int(v[1]));
  };
  m.hog.window = size_attr("window");
  m.hog.block = size_attr("block");
  m.hog.block_stride = size_attr("block_stride");
  m.hog.cell = size_attr("cell");
  m.hog.bins = int(f.attr_int("/hog", "bins"));
  m.hog.l2hys_clip = f.attr_double("/hog", "l2hys_clip");
  m.hog.win_sigma = f.attr_double("/hog", "win_sigma");
  m.hog.gamma_correction = f.attr_int("/hog", "gamma_correction") != 0;
  m.hog.signed_gradient = f.attr_int("/hog", "signed_gradient") != 0;
  m.hog.validate(path);
  if (f.attr_int("/hog", "descriptor_size") != m.hog.descriptor_size())
    bad("hog/descriptor_size", "stored size does not follow from the stored HOG parameters");
  if (expected && *expected != m.hog)
    bad("hog", "HOG parameters differ from the caller's (model vs expected): " + m.hog.difference(*expected));
  const std::string kind = f.attr_string("/weak", "kind");
  if (kind == "joint") m.kind = WeakKind::joint;
  else if (kind != "single") bad("weak/kind", "unknown weak-learner kind '" + kind + "' (single or joint)");
  m.bins = int(f.attr_int("/weak", "bins"));
  m.joint_bins = int(f.attr_int("/weak", "joint_bins"));
  m.feature = f.read<std::int32_t>("/weak/feature");
  m.lo = f.read<float>("/weak/lo");
  m.inv_width = f.read<float>("/weak/inv_width");
  if (m.joint()) {
    m.feature2 = f.read<std::int32_t>("/weak/feature2");
    m.lo2 = f.read<float>("/weak/lo2");
    m.inv_width2 = f.read<float>("/weak/inv_width2");
  }
  m.outputs = f.read<float>("/weak/outputs");
  if (f.attr_int("/weak", "count") != std::int64_t(m.feature.size()))
    bad("weak/count", "count attribute does not match the stored learners");
  m.training_digest = f.attr_string("/training", "digest");
  m.training_samples = f.attr_int("/training", "samples");
  const std::string names = f.attr_string("/training", "metric_names");
  const std::vector<double> values = f.attr_doubles("/training", "metric_values");
  std::size_t start = 0, i = 0;
  while (!names.empty() && start <= names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    if (i >= values.size()) bad("training/metric_values", "fewer values than metric names");
    m.metrics[names.substr(start, end - start)] = values[i++];
    start = end + 1;
  }
  m.validate(path);
  return m;
}

}  // namespace tagalong
