#pragma once
// Whole text files (plain or gzip, told apart by zlib) and a fast
// whitespace tokenizer for the line-based log formats.
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace tagalong::io {

struct TextFile {
  std::string text;
  bool gzip = false;
  // The gzip stream ended early: `text` holds what could be decompressed,
  // cut back to the last complete line.
  bool truncated = false;
};

// InputError if missing, unreadable, corrupt gzip data, or larger than
// max_bytes once decompressed (a guard against gzip bombs).
TextFile read_text_file(const std::string& path, std::uint64_t max_bytes = std::uint64_t(4) << 30);

// Same, from bytes in memory (gzip or plain), for the fuzz targets.
TextFile text_from_bytes(const std::string& name, const std::uint8_t* data, std::size_t size,
                         std::uint64_t max_bytes = std::uint64_t(1) << 30);

// Writes `text` gzip-compressed (RuntimeError on failure).
void write_gzip_file(const std::string& path, const std::string& text, int level = 6);

// Splits one line into whitespace-separated tokens and parses numbers
// without allocating.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : p_(line.data()), e_(line.data() + line.size()) {}
  // Next token; empty at the end of the line.
  std::string_view next() {
    while (p_ < e_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    const char* b = p_;
    while (p_ < e_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r') ++p_;
    return {b, std::size_t(p_ - b)};
  }
  // False when the next token is missing or is not a whole number of type T.
  template <typename T>
  bool number(T& out) {
    const std::string_view t = next();
    if (t.empty()) return false;
    const char* b = t.data();
    if (*b == '+') ++b;  // from_chars refuses a leading '+'
    const auto r = std::from_chars(b, t.data() + t.size(), out);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
  }
  bool at_end() {
    while (p_ < e_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    return p_ >= e_;
  }

 private:
  const char* p_;
  const char* e_;
};

// Calls f(line_number, line) for each line (without the newline).
template <typename F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t pos = 0, lineno = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    f(++lineno, text.substr(pos, end - pos));
    pos = end + 1;
  }
}

}  // namespace tagalong::io
