#include "tracking/cue_set.hpp"

#include "core/error.hpp"

namespace tagalong::tracking {

std::string CueSet::name() const {
  static const char* names[] = {"L", "H", "C"};
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (on[std::size_t(i)]) s += (s.empty() ? "" : "+") + std::string(names[i]);
  return s;
}

CueSet CueSet::parse(const std::string& s, const std::string& file, const std::string& field) {
  CueSet c;
  c.on = {false, false, false};
  std::size_t i = 0;
  while (i < s.size()) {
    const char ch = s[i];
    const int idx = ch == 'L' ? 0 : ch == 'H' ? 1 : ch == 'C' ? 2 : -1;
    if (idx < 0 || c.on[std::size_t(idx)]) break;
    c.on[std::size_t(idx)] = true;
    ++i;
    if (i == s.size()) return c;
    if (s[i] != '+') break;
    ++i;
  }
  throw InputError(file, field, "cue set '" + s + "' is not one of L, H, C joined by '+' (e.g. L+H+C)");
}

std::vector<CueSet> CueSet::all_subsets() {
  std::vector<CueSet> out;
  for (const char* n : {"L", "H", "C", "L+H", "L+C", "H+C", "L+H+C"}) out.push_back(parse(n));
  return out;
}

}  // namespace tagalong::tracking
