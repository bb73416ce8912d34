#pragma once
// Dalal-Triggs HOG with cv::HOGDescriptor's layout and values, for any window
// size (the Daimler crops are 18x36), plus a precomputed path for scoring many
// windows of one image:
//
//   HogLevel  one image at one scale: gradients, then every block's L2-Hys
//             normalised histogram at every position of the block grid, once.
//             A window's descriptor is a gather of its blocks (no arithmetic),
//             so a classifier reading a few hundred dimensions scores a window
//             in well under a microsecond.
//   HogImage  a pyramid of HogLevels for one frame, so that a region of any
//             pixel size (the tracker's person boxes) is read at the level
//             where it is window-sized.
//
// Layout (as cv::HOGDescriptor): blocks ordered column-major over the window
// (x outer, y inner); inside a block, cells column-major, then `bins` bins.
// A block's histogram uses a Gaussian spatial weight centred on the block
// (sigma = win_sigma, or (block_w + block_h) / 8) and bilinear weights to the
// block's cell centres; orientation is linearly split between the two nearest
// bins (bin centres at (i + 0.5) * 180 / bins degrees for unsigned gradients).
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "core/config.hpp"

namespace tagalong {

struct HogParams {
  // Daimler 18x36 setup: the OpenCV reference layout (6x6 blocks of
  // 2x2 cells of 3x3 px, block stride 3 px) with 18 signed orientation bins
  // -> 5 x 11 blocks x 72 = 3,960 dimensions. The paper does not give its HOG
  // layout; this is ours: on Daimler T1, signed 18 bins took our boosted EER
  // from 0.132 (9 unsigned bins) to 0.104 at 500 weak learners, where finer
  // strides or cells did not help (issue-2 note, table).
  cv::Size window{18, 36};
  cv::Size block{6, 6};
  cv::Size block_stride{3, 3};
  cv::Size cell{3, 3};
  int bins = 18;
  double l2hys_clip = 0.2;       // Dalal-Triggs / OpenCV default
  double win_sigma = -1;         // <= 0: (block_w + block_h) / 8, as OpenCV
  bool gamma_correction = false; // sqrt of intensities before gradients
  bool signed_gradient = true;   // 0..360 deg (Dalal-Triggs chose 0..180 for INRIA; on the grey
                                 // Daimler crops the contrast sign of the body outline helps)

  // Reads section `hog` (keys: window, block, block_stride, cell as [w, h];
  // bins, l2hys_clip, win_sigma, gamma_correction, signed_gradient);
  // validates the result.
  static HogParams from_yaml(const ConfigReader& section);
  // InputError (file "", field = the offending parameter) unless the layout
  // is consistent: cells tile the block, blocks tile the window at the stride.
  void validate(const std::string& file = "") const;

  int cells_per_block() const { return (block.width / cell.width) * (block.height / cell.height); }
  int block_hist_size() const { return cells_per_block() * bins; }
  cv::Size blocks_per_window() const {
    return {(window.width - block.width) / block_stride.width + 1,
            (window.height - block.height) / block_stride.height + 1};
  }
  int descriptor_size() const { return blocks_per_window().area() * block_hist_size(); }
  double sigma() const { return win_sigma > 0 ? win_sigma : (block.width + block.height) / 8.0; }

  // Field-by-field difference for error messages ("" when equal).
  std::string difference(const HogParams& other) const;
  bool operator==(const HogParams& o) const { return difference(o).empty(); }
  bool operator!=(const HogParams& o) const { return !(*this == o); }
};

// One image at one scale, with every block histogram precomputed.
class HogLevel {
 public:
  HogLevel() = default;
  // `image`: 8-bit grey or BGR (converted to grey). `scale`: the factor by
  // which `image` was resized from the frame (recorded, not applied).
  HogLevel(const cv::Mat& image, const HogParams& params, double scale = 1.0);

  const HogParams& params() const { return p_; }
  double scale() const { return scale_; }
  cv::Size image_size() const { return size_; }
  // Block positions are on a grid of `grid_step()` px (gcd of block stride and
  // cell size); grid (gx, gy) is the block whose top-left is at
  // (gx * step.w, gy * step.h).
  cv::Size grid_step() const { return step_; }
  cv::Size grid_size() const { return grid_; }
  // How many grid steps one block stride is.
  cv::Size stride_in_steps() const { return stride_steps_; }
  // Number of window positions along x and y (0 when the image is smaller
  // than the window).
  cv::Size window_positions() const;
  bool window_fits(int gx, int gy) const;
  // The normalised histogram (block_hist_size floats) of block (gx, gy).
  const float* block(int gx, int gy) const {
    return blocks_.data() + (std::size_t(gy) * grid_.width + gx) * std::size_t(bhs_);
  }
  const float* blocks_data() const { return blocks_.data(); }
  // Offset of descriptor dimension `d` relative to the window's first block
  // (add to window_base()): lets a classifier read dimensions directly.
  std::size_t dimension_offset(int d) const;
  std::size_t window_base(int gx, int gy) const { return (std::size_t(gy) * grid_.width + gx) * std::size_t(bhs_); }
  // The window descriptor at grid position (gx, gy) (descriptor_size floats).
  void descriptor(int gx, int gy, float* out) const;
  std::vector<float> descriptor(int gx, int gy) const;

 private:
  HogParams p_;
  double scale_ = 1.0;
  cv::Size size_, step_, grid_, stride_steps_;
  int bhs_ = 0;
  std::vector<float> blocks_;  // grid_.area() x block_hist_size
};

struct HogImageOptions {
  // Range of region heights (frame pixels) the pyramid serves; a region
  // outside it is read at the nearest level. <= 0: window height .. frame height.
  double min_region_height_px = 0;
  double max_region_height_px = 0;
  double scale_step = 1.1;  // ratio between neighbouring levels (our choice)
};

// A frame's HOG pyramid: level k is the frame resized by s_k, where s_0 maps
// the smallest region height to the window height and s_{k+1} = s_k / step.
class HogImage {
 public:
  HogImage() = default;
  HogImage(const cv::Mat& frame, const HogParams& params, const HogImageOptions& opt = {});

  const HogParams& params() const { return p_; }
  cv::Size frame_size() const { return frame_size_; }
  const std::vector<HogLevel>& levels() const { return levels_; }
  const cv::Mat& grey() const { return grey_; }

  // Where a frame region is read: the level whose scale maps the region
  // height closest (in log scale) to the window height, and the nearest grid
  // position of the region's top-left corner there. Returns false when no
  // level can hold a whole window near the region (then use the resize path).
  struct Placement {
    int level = -1, gx = 0, gy = 0;
  };
  bool place(const cv::Rect& region, Placement& out) const;

 private:
  HogParams p_;
  cv::Size frame_size_;
  cv::Mat grey_;
  std::vector<HogLevel> levels_;
};

// Descriptor of one window-sized image (e.g. a Daimler crop); InputError when
// its size is not the window size.
std::vector<float> hog_descriptor(const cv::Mat& window_image, const HogParams& params);
// Resize path: the region (clamped to the frame, edges replicated where it
// sticks out) resized to the window, then its descriptor.
std::vector<float> hog_descriptor_of_region(const cv::Mat& frame, const cv::Rect& region, const HogParams& params);
// The region resized to the window (grey, 8-bit), as above.
cv::Mat region_to_window(const cv::Mat& frame, const cv::Rect& region, const cv::Size& window);

}  // namespace tagalong
