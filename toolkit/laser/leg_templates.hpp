#pragma once
// The range-pattern cue L(R) (paper Eq. 5-7): the scan around a representative
// point, relative to its range U, against seven metric leg templates. The
// template width A (in beams) depends on U, so each template is sampled per
// distance (bins of sample_bin_m) once, when the matcher is built.
#include <cstddef>
#include <vector>

#include "core/laser_scan.hpp"
#include "laser/laser_options.hpp"
#include "laser/representative_points.hpp"

namespace tagalong::laser {

struct LegScore {
  double L = 0;               // 2 A T_max - S (mm), Eq. 5; divided by 2A+1 with per_beam_score
  double S = 0;               // best template's sum of |differences| (mm), Eq. 6
  int A = 0;                  // half-width in beams, Eq. 7
  int best_template = -1;     // index into LaserOptions::templates
};

class LegTemplateMatcher {
 public:
  // angle_increment_rad of the scans to score; templates are sampled for
  // ranges up to max_range_m (beyond, the last bin is used).
  LegTemplateMatcher(const LaserOptions& opt, double angle_increment_rad, double max_range_m);

  // T_i(k) in mm for template i at range U, k = -A..A (size 2A+1).
  const std::vector<float>& sampled(std::size_t template_index, double range_m) const;
  int half_width_beams(double range_m) const;
  // Score of one point; beams outside the scan or invalid read as T_max, the
  // observed differences D - U are clipped to [0, T_max] (see the source).
  LegScore score(const LaserScan& scan, const RepresentativePoint& p) const;
  std::vector<LegScore> score_all(const LaserScan& scan, const std::vector<RepresentativePoint>& pts) const;
  double angle_increment_rad() const { return inc_; }
  const LaserOptions& options() const { return opt_; }

 private:
  std::size_t bin(double range_m) const;
  LaserOptions opt_;
  double inc_;
  std::vector<int> A_;                              // per bin
  std::vector<std::vector<std::vector<float>>> T_;  // [bin][template][k + A]
};

}  // namespace tagalong::laser
