#include <cmath>

#include <doctest/doctest.h>

#include "experiments/sim/person_motion.hpp"

using namespace tagalong::sim;

namespace {
// Largest leg separation along the walking direction (x) over a window.
double max_sep(const PersonMotion& m, double t0, double t1) {
  double mx = 0;
  for (double t = t0; t < t1; t += 0.005) {
    const PersonPose p = m.at(t);
    mx = std::max(mx, std::abs(p.legs_m[0].x() - p.legs_m[1].x()));
  }
  return mx;
}
}  // namespace

TEST_CASE("scripted waypoints give positions, velocities and pauses") {
  std::vector<Waypoint> w{{0, 0, 1.0, 0}, {4, 0, 2.0, 1.0}, {4, 3, 1.0, 0}};
  PersonMotion m(PersonMotion::keys_from_waypoints(w, 1.0), false);
  CHECK_FALSE(m.at(0.5).exists);
  const PersonPose a = m.at(2.0);  // 1 s into the 2 m/s leg that starts at 1 s
  CHECK(a.exists);
  CHECK(a.pos_m.x() == doctest::Approx(2.0));
  CHECK(a.vel_mps.x() == doctest::Approx(2.0));
  const PersonPose pause = m.at(3.5);  // arrived at 3.0, pausing until 4.0
  CHECK(pause.pos_m.x() == doctest::Approx(4.0));
  CHECK(pause.vel_mps.norm() == doctest::Approx(0.0));
  const PersonPose up = m.at(5.0);
  CHECK(up.pos_m.y() == doctest::Approx(1.0));
  CHECK(up.heading_rad == doctest::Approx(M_PI / 2));
  CHECK(m.end_s() == doctest::Approx(7.0));
  CHECK(m.at(100).exists);  // stays at the goal
  PersonMotion leaving(PersonMotion::keys_from_waypoints(w, 1.0), true);
  CHECK_FALSE(leaving.at(7.5).exists);
}

TEST_CASE("leg separation and gait phase follow walking speed") {
  GaitOptions g;
  for (double v : {0.5, 1.0, 1.5}) {
    PersonMotion m(PersonMotion::keys_from_waypoints({{0, 0, v, 0}, {100, 0, v, 0}}, 0.0), false, g);
    const double f = stride_frequency_hz(g, v);
    // Stride length times frequency is the speed.
    CHECK(stride_length_m(g, v) * f == doctest::Approx(v));
    // Phase advances 2 pi f per second.
    CHECK(m.at(3.0).gait_phase_rad - m.at(2.0).gait_phase_rad == doctest::Approx(2 * M_PI * f));
    // Peak separation along the heading is the swing amplitude for this speed.
    CHECK(max_sep(m, 1.0, 1.0 + 2.0 / f) == doctest::Approx(leg_swing_amplitude_m(g, v)).epsilon(0.01));
    // Legs are hip width apart sideways.
    const PersonPose p = m.at(1.234);
    CHECK(std::abs(p.legs_m[0].y() - p.legs_m[1].y()) == doctest::Approx(g.hip_width_m));
    // Legs stay centred on the person.
    CHECK(((p.legs_m[0] + p.legs_m[1]) / 2 - p.pos_m).norm() < 1e-12);
  }
  // Faster walking: longer strides, quicker steps, wider swing.
  CHECK(stride_length_m(g, 1.5) > stride_length_m(g, 0.5));
  CHECK(stride_frequency_hz(g, 1.5) > stride_frequency_hz(g, 0.5));
  CHECK(leg_swing_amplitude_m(g, 1.5) > leg_swing_amplitude_m(g, 0.5));
  // At 1.3 m/s the peak separation at 0.3 m is about half a metre.
  CHECK(leg_swing_amplitude_m(g, 1.3) == doctest::Approx(0.5).epsilon(0.1));
  // Standing still: no swing.
  PersonMotion still(PersonMotion::keys_from_waypoints({{0, 0, 1, 5.0}, {1, 0, 1, 0}}, 0.0), false, g);
  CHECK(max_sep(still, 0.0, 4.0) < 1e-12);
}
