#pragma once
// The embedded default where ../shared/data/daimler is absent: a small
// pedestrian / non-pedestrian set the project renders itself, written in the
// Daimler layout (DIR/<set>/ped_examples, DIR/<set>/non-ped_examples, 18x36
// 8-bit PGM) so that every command reads it exactly like the real one.
// Pedestrians: head, torso, arms and legs in a random walking pose, darker or
// lighter than a textured background (noise, stripes, blobs). Non-pedestrians:
// the same backgrounds with clutter: poles, boxes, blobs, edges.
#include <cstdint>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

namespace tagalong {

struct SyntheticDaimlerOptions {
  std::vector<std::string> sets{"1", "2", "3", "T1"};
  int positives_per_set = 300;
  int negatives_per_set = 300;
  cv::Size crop{18, 36};
  std::uint64_t seed = 1;
};

cv::Mat render_synthetic_pedestrian(std::uint64_t seed, cv::Size crop);
cv::Mat render_synthetic_background(std::uint64_t seed, cv::Size crop);
// Writes the set under `dir` (created); returns `dir`. Every crop depends
// only on (seed, set, class, index).
std::string write_synthetic_daimler(const std::string& dir, const SyntheticDaimlerOptions& opt = {});

}  // namespace tagalong
