#pragma once
// The simulated camera: a pinhole camera (core CameraModel) that renders
// floor, walls and ceiling by casting one ray per image column through the grid (textured, with lamps along the corridor and
// distance falloff), then obstacles and people as upright figures in
// painter's order (far to near), clipped per column by the wall depth. The
// same figure geometry gives the truth boxes and visible fractions. A pitched
// or rolled camera is rendered through a level one and warped by the
// rotation's homography (exact for a rotation about the optical centre).
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

#include "core/camera_model.hpp"
#include "core/log.hpp"
#include "core/pose2.hpp"
#include "experiments/sim/inria_cutout.hpp"
#include "experiments/sim/person_motion.hpp"
#include "experiments/sim/ray_caster.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/world.hpp"

namespace tagalong::sim {

// How one person looks: procedural clothes, or a real cut-out (BGRA, alpha =
// person mask) drawn upright over the figure's box, feet on the floor, head
// at height_m, width from the cut-out's aspect.
struct FigureStyle {
  Clothes clothes;
  double height_m = 1.7;
  std::shared_ptr<const Cutout> cutout;  // null = procedural
};

// One upright, camera-facing rectangle (or ellipse) of a figure.
struct Billboard {
  double depth_m;               // along the optical axis
  double u0, u1, v0, v1;        // pixel extent (unclipped)
  Rgb colour;
  bool ellipse = false;
  int owner;                    // person id, or -1 for obstacles
  int part = 0;                 // 0 leg, 1 torso, 2 head, 3 obstacle, 4 cut-out person
  const Cutout* cut = nullptr;  // part 4: the picture; its alpha is the figure's shape
  const cv::Mat* texture = nullptr;  // part 3: BGR picture stretched over the face (null = plain colour)
};

CameraModel camera_model(const CameraSpec& spec);

class CameraRenderer {
 public:
  CameraRenderer(const World& world, const GridRayCaster& grid, const CameraModel& cam,
                 double lighting_variation, std::uint64_t seed);

  // The billboards of every person and obstacle in front of the camera.
  std::vector<Billboard> figures(const Pose2& robot_world, const std::vector<PersonPose>& people,
                                 const std::vector<FigureStyle>& styles, double t_s) const;
  // Per person: image box (clipped to the image; w = 0 when out of view) and
  // the share of its in-image pixels that nothing nearer hides.
  void boxes(const Pose2& robot_world, const std::vector<Billboard>& figs, std::size_t n_people,
             std::vector<PersonState*>& states) const;
  // The picture (BGR).
  cv::Mat render(const Pose2& robot_world, const std::vector<Billboard>& figs,
                 const std::vector<PersonPose>& people, const std::vector<FigureStyle>& styles,
                 double t_s) const;
  // The same into `img` (reused between frames: no 1 MB allocation per frame).
  void render_into(const Pose2& robot_world, const std::vector<Billboard>& figs, cv::Mat& img) const;

  const CameraModel& camera() const { return cam_; }
  // The level camera the picture is rendered through (= camera() unless the
  // camera is pitched or rolled); billboards are in its pixels.
  const CameraModel& view_camera() const { return view_cam_; }

 private:
  struct Column {
    double depth_m;  // wall depth along the optical axis (inf = none)
    double tex_u_m;  // position along the wall face
    double hit_x_m;  // world x of the hit (for lighting)
    bool x_face;
  };
  void columns(const Pose2& robot_world, std::vector<Column>& cols) const;
  void setup_tilt();
  cv::Rect2d to_real(const cv::Rect2d& level_box) const;  // bounding box in the real picture
  void render_level(const Pose2& robot_world, const std::vector<Billboard>& figs, cv::Mat& img) const;
  void columns_uncached(const Pose2& robot_world, std::vector<Column>& cols, const CameraIntrinsics& k) const;
  // One renderer serves one run on one thread; the cache is not shared.
  mutable std::vector<Column> cache_;
  mutable Pose2 cache_pose_;
  mutable bool cache_valid_ = false;
  float light(double x_m, double y_m) const;  // 1 - variation at the darkest, 1 under a lamp... and between
  float lamp(double x_m) const;

  const World& world_;
  const GridRayCaster& grid_;
  CameraModel cam_, view_cam_;
  bool tilted_ = false;
  cv::Matx33d level_to_real_ = cv::Matx33d::eye();  // homography, level pixels -> real pixels
  double lighting_;
  double lamp_phase_;
  cv::Mat noise_;   // 256 x 256 CV_32F texture around 1.0
  cv::Mat noise8_;  // the same as bytes
  float noise_lut_[256];
  std::vector<float> light_x_, light_y_, lamp_;  // one lamp period, tabulated
};

// Encodes a BGR picture as a JPEG CameraFrame.
CameraFrame encode_frame(const cv::Mat& bgr, double stamp_s, int quality);

}  // namespace tagalong::sim
