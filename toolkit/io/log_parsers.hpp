#pragma once
// The text log parsers behind read_carmen / read_dpslam, on text already in
// memory: `name` is used in messages (the file path). Exposed for the fuzz
// targets and for tests on made text.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/log.hpp"
#include "io/log_reader.hpp"

namespace tagalong::io {

Log parse_carmen(const std::string& name, std::string_view text, const LogReadOptions& opt = {});
Log parse_dpslam(const std::string& name, std::string_view text, const LogReadOptions& opt = {});

// Width and height of a JPEG (SOF marker) or PNG (IHDR) without decoding
// it; {0, 0} when neither is found.
std::pair<int, int> encoded_image_size(const std::vector<std::uint8_t>& bytes);

// Shared by the readers: count invalid beams and non-monotonic stamps into
// log.info (and a warning line for each kind found).
void finish_log(Log& log);

// Reads a plain or gzip text log with one of the parsers above; a gzip stream
// cut short is a counted warning, not an error.
using TextLogParser = Log (*)(const std::string& name, std::string_view text, const LogReadOptions& opt);
Log read_text_log(const std::string& path, const LogReadOptions& opt, TextLogParser parse);

}  // namespace tagalong::io
