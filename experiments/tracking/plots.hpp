#pragma once
// OpenCV-drawn figures of the tracker: values against view angle (the paper's
// Figs. 13, 15, 16, 17) and particles on the scan (Figs. 12, 20).
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/laser_scan.hpp"
#include "tracking/tracker.hpp"

namespace tagalong::track {

// One panel: y against x (points joined in x order), optional vertical
// marker (the true target's angle).
cv::Mat plot_panel(const std::vector<double>& x, const std::vector<double>& y, const std::string& title,
                   const std::string& xlabel, std::optional<double> marker_x, cv::Size size = {720, 200});
// VL, VH, VC and V of a frame's points against view angle in degrees, positive
// to the right as in the paper; the panels of cues not in use say so.
cv::Mat plot_values(const tracking::FrameResult& fr, const tracking::CueSet& cues, std::optional<double> target_angle_deg);
// Top view: scan end points, particles, estimate, truth (if any).
cv::Mat plot_particles(const LaserScan& scan, const std::vector<Eigen::Vector2d>& particles, const Eigen::Vector2d& estimate,
                       std::optional<Eigen::Vector2d> truth, double half_size_m = 2.0);

}  // namespace tagalong::track
