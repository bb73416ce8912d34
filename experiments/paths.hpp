#pragma once
// Where the shared data is, and how many threads to use by default.
#include <string>

namespace tagalong {

// $TAGALONG_DATA if set, else the first of ./../shared/data, the source tree's
// ../shared/data; "" when none exists.
std::string default_data_dir();
// A subfolder of the data dir, or "" when it is absent.
std::string data_subdir(const std::string& data_dir, const std::string& sub);
int default_threads();

}  // namespace tagalong
