#include "train/daimler.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"

namespace tagalong {
namespace fs = std::filesystem;

std::size_t LabelledCrops::positives() const {
  return std::size_t(std::count(labels.begin(), labels.end(), std::int8_t(1)));
}

namespace {

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e == ".pgm" || e == ".png" || e == ".ppm" || e == ".jpg" || e == ".bmp";
}

std::vector<fs::path> class_files(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw InputError(folder.string(), "", "missing folder (expected Daimler layout <set>/ped_examples, <set>/non-ped_examples)");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
  if (files.empty()) throw InputError(folder.string(), "", "no image files in this folder");
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

LabelledCrops load_daimler(const std::string& dir, const std::vector<std::string>& sets, const DaimlerOptions& opt) {
  if (!fs::is_directory(dir)) throw InputError(dir, "--daimler", "missing folder");
  if (sets.empty()) throw InputError(dir, "--sets", "no sets given");
  struct Item {
    fs::path path;
    std::string name;
    std::int8_t label;
  };
  std::vector<Item> items;
  for (const std::string& set : sets) {
    const fs::path sd = fs::path(dir) / set;
    if (!fs::is_directory(sd)) throw InputError(sd.string(), "set " + set, "missing set folder");
    for (auto [sub, label] : {std::pair<const char*, std::int8_t>{"ped_examples", 1}, {"non-ped_examples", -1}}) {
      std::vector<fs::path> files = class_files(sd / sub);
      if (opt.max_per_class > 0 && files.size() > opt.max_per_class) files.resize(opt.max_per_class);
      for (const auto& f : files) items.push_back({f, set + "/" + sub + "/" + f.filename().string(), label});
    }
  }
  std::vector<cv::Mat> images(items.size());
  std::vector<std::string> errors(items.size());
#pragma omp parallel for schedule(static) num_threads(std::max(1, opt.threads))
  for (long i = 0; i < long(items.size()); ++i) {
    cv::Mat img = cv::imread(items[std::size_t(i)].path.string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) errors[std::size_t(i)] = "unreadable image";
    else if (img.size() != opt.crop)
      errors[std::size_t(i)] = "crop is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + ", expected " +
                               std::to_string(opt.crop.width) + "x" + std::to_string(opt.crop.height);
    images[std::size_t(i)] = img;
  }
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!errors[i].empty()) throw InputError(items[i].path.string(), errors[i][0] == 'c' ? "size" : "", errors[i]);

  LabelledCrops out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.images.push_back(images[i]);
    out.labels.push_back(items[i].label);
    out.files.push_back(items[i].name);
    if (opt.mirror_positives && items[i].label > 0) {
      cv::Mat flipped;
      cv::flip(images[i], flipped, 1);
      out.images.push_back(flipped);
      out.labels.push_back(1);
      out.files.push_back(items[i].name + "#mirror");
    }
  }
  return out;
}

std::vector<std::string> split_sets(const std::string& list, const std::string& what) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    std::string s = list.substr(start, end - start);
    s.erase(0, s.find_first_not_of(' '));
    s.erase(s.find_last_not_of(' ') + 1);
    if (!s.empty()) out.push_back(s);
    start = end + 1;
  }
  if (out.empty()) throw InputError("", what, "empty set list '" + list + "'");
  return out;
}

std::string file_list_digest(std::vector<std::string> files) {
  std::sort(files.begin(), files.end());
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& f : files) {
    for (unsigned char c : f) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0x0a) * 1099511628211ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace tagalong
