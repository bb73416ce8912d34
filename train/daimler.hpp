#pragma once
// Loader for the Daimler Mono Pedestrian Classification Benchmark in its
// original layout: DIR/<set>/ped_examples/*.pgm and DIR/<set>/non-ped_examples/*.pgm
// for sets 1, 2, 3, T1, T2 (any set name is accepted). Files are read in
// sorted order so that everything downstream is reproducible.
#include <cstdint>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

namespace tagalong {

struct LabelledCrops {
  std::vector<cv::Mat> images;      // 8-bit grey, window-sized
  std::vector<std::int8_t> labels;  // +1 pedestrian, -1 non-pedestrian
  std::vector<std::string> files;   // "<set>/<folder>/<name>" (mirrors end in "#mirror")
  std::size_t positives() const;
  std::size_t negatives() const { return labels.size() - positives(); }
};

struct DaimlerOptions {
  cv::Size crop{18, 36};           // every crop must have this size
  bool mirror_positives = false;   // add each pedestrian flipped left-right
  std::size_t max_per_class = 0;   // per set and class, first N in sorted order; 0 = all
  int threads = 1;
};

// InputError naming the path for: a missing set or class folder, an empty
// class folder, an unreadable file, a crop of the wrong size.
LabelledCrops load_daimler(const std::string& dir, const std::vector<std::string>& sets, const DaimlerOptions& opt = {});

// "1,2,3" -> {"1","2","3"}; InputError (field `what`) on an empty list.
std::vector<std::string> split_sets(const std::string& list, const std::string& what = "--sets");

// 64-bit FNV-1a digest (hex) of the file list, order-independent (sorted first).
std::string file_list_digest(std::vector<std::string> files);

}  // namespace tagalong
