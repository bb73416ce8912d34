#pragma once
// Which of the three cues (L range pattern, H HOG, C colour) take part. The
// ablations switch cues by this configuration only; fusion and filter run the
// same code for every subset.
#include <array>
#include <string>
#include <vector>

namespace tagalong::tracking {

enum Cue { kL = 0, kH = 1, kC = 2 };

struct CueSet {
  std::array<bool, 3> on{true, true, true};
  bool has(Cue c) const { return on[std::size_t(c)]; }
  int count() const { return int(on[0]) + int(on[1]) + int(on[2]); }
  // "L", "H+C", "L+H+C" ...; parse throws InputError on anything else.
  std::string name() const;
  static CueSet parse(const std::string& s, const std::string& file = "", const std::string& field = "cues");
  // The seven non-empty subsets in the order L, H, C, L+H, L+C, H+C, L+H+C.
  static std::vector<CueSet> all_subsets();
};

}  // namespace tagalong::tracking
