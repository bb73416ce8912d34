#pragma once
// Result files that are whole or absent: a batch that dies keeps what it
// finished, and a rerun that skips existing files never reads half of one.
#include <string>

namespace tagalong {

// Writes `text` to a temporary name beside `path` and renames it into place
// (rename is atomic within a file system). RuntimeError naming the file when
// it cannot be written.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace tagalong
