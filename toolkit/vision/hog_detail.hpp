#pragma once
// The pieces of HOG that HogLevel (hog.cpp) and the box scorer
// (vision/box_scorer.hpp) share, so that both compute bit-identical block
// histograms from the same pixels. Not a public interface.
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

#include "vision/hog.hpp"

namespace tagalong::hog_detail {

// Per-pixel contributions of a block to its cells: the Gaussian weight times
// the bilinear weight to each cell centre inside the block (cells outside the
// block simply receive nothing, as in cv::HOGDescriptor).
struct PixelVote {
  int dy, dx;        // pixel offset inside the block
  int n = 0;         // cells receiving a share
  int hist_ofs[4];   // cell offset into the block histogram
  float weight[4];
};
std::vector<PixelVote> block_votes(const HogParams& p);

// Gradient orientation votes of every pixel of a grey image: magnitude split
// between the two nearest bins (m0 to bin b0, m1 to bin b1). Buffers are
// reused between calls of the same size (no allocation then).
struct OrientationVotes {
  int width = 0, height = 0;
  std::vector<float> m0, m1;
  std::vector<std::uint8_t> b0, b1;
  cv::Mat f, padded, dx, dy, mag, ang;  // scratch
};
void orientation_votes(const cv::Mat& grey8, const HogParams& p, OrientationVotes& out);

// The L2-Hys normalised histogram (block_hist_size floats) of the block whose
// top-left pixel is (x0, y0).
void block_histogram(const OrientationVotes& o, const std::vector<PixelVote>& votes, int x0, int y0,
                     const HogParams& p, float* h);

}  // namespace tagalong::hog_detail
