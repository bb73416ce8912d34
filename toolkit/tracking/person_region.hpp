#pragma once
// The image region a person of configured height and width standing at a
// floor point would cover (sections 3.3-3.4: "by setting the size of person,
// size and position of the image region are determined").
#include <optional>
#include <vector>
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

// The whole box a person standing at p_base_m (floor position, robot base
// frame) projects to, not clipped by the image. Empty when the person is
// behind the camera or too small (min_height_px).
std::optional<cv::Rect> person_box(const CameraModel& cam, const Eigen::Vector2d& p_base_m,
                                   const PersonRegionOptions& opt);
// Share of `box`'s area inside an image of size `image` (0 for an empty box).
double visible_share(const cv::Rect& box, const cv::Size& image);
// person_box clipped to the image. Empty when person_box is, or when less
// than min_visible of the box is inside the image.
std::optional<cv::Rect> person_region(const CameraModel& cam, const Eigen::Vector2d& p_base_m,
                                      const PersonRegionOptions& opt);

// Where the person a representative point belongs to stands: per point, the
// centroid of the points within radius_m of it (itself included). A point on
// one leg of a person then gets the middle between the legs, a point on a
// wall stays on the wall. radius_m <= 0 returns the points.
std::vector<Eigen::Vector2d> local_centroids(const std::vector<Eigen::Vector2d>& xy_m, double radius_m);

// The classifier window for a person box: the box's height times `scale` (the
// margin the training crops leave around the person), at the window's
// aspect (width / height), about the box's centre. May leave the image.
// `raise`: the window moved up by this share of its height (image y grows down).
cv::Rect hog_window(const cv::Rect& person_box_px, double scale, double window_aspect, double raise = 0.0);

// `box` with its top-left corner and height on a grid of 1/snap of its
// height, width from `aspect` (width / height); snap 0 leaves it. Neighbouring
// points of one person then share a box, scored once.
cv::Rect snap_box(const cv::Rect& box, int snap, double aspect);

}  // namespace tagalong::tracking
