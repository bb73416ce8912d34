#pragma once
// The image region a person of configured height and width standing at a
// floor point would cover (sections 3.3-3.4: "by setting the size of person,
// size and position of the image region are determined").
#include <optional>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera_model.hpp"

namespace tagalong::tracking {

struct PersonRegionOptions {
  double height_m = 1.7;      // our choice: an average adult
  double width_m = 0.5;       // shoulder width plus arms (our choice)
  int min_height_px = 24;     // smaller regions carry no usable HOG or colour
  double min_visible = 0.5;   // share of the region inside the image to count
};

// p_base_m: the person's floor position in the robot base frame. Empty when the
// person is behind the camera, too small, or mostly outside the image.
std::optional<cv::Rect> person_region(const CameraModel& cam, const Eigen::Vector2d& p_base_m,
                                      const PersonRegionOptions& opt);

}  // namespace tagalong::tracking
