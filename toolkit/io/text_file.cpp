#include "io/text_file.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace tagalong::io {
namespace {

bool is_gzip(const std::uint8_t* d, std::size_t n) { return n >= 2 && d[0] == 0x1f && d[1] == 0x8b; }

void cut_to_last_line(std::string& s) {
  const std::size_t nl = s.rfind('\n');
  s.resize(nl == std::string::npos ? 0 : nl + 1);
}

// Inflates a gzip stream (possibly several members back to back, as `cat
// a.gz b.gz` makes) with zlib's streaming API, so a short or damaged stream
// is reported rather than read past.
TextFile inflate_all(const std::string& name, const std::uint8_t* data, std::size_t size, std::uint64_t max_bytes) {
  TextFile out;
  out.gzip = true;
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) throw RuntimeError(name + ": zlib init failed");
  zs.next_in = const_cast<Bytef*>(data);
  zs.avail_in = uInt(std::min<std::size_t>(size, 1u << 30));
  char buf[1 << 16];
  int st = Z_OK;
  for (;;) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    st = inflate(&zs, Z_NO_FLUSH);
    out.text.append(buf, sizeof buf - zs.avail_out);
    if (out.text.size() > max_bytes) {
      inflateEnd(&zs);
      throw InputError(name, "", "decompresses to more than " + std::to_string(max_bytes >> 20) + " MiB");
    }
    if (st == Z_STREAM_END) {
      const std::size_t used = std::size_t(zs.next_in - data);
      // Another member follows?
      if (used + 2 <= size && is_gzip(data + used, size - used)) {
        inflateReset(&zs);
        continue;
      }
      break;
    }
    if (st == Z_OK) {
      if (zs.avail_in == 0) {
        const std::size_t used = std::size_t(zs.next_in - data);
        if (used >= size) {  // input ran out before the stream's end
          out.truncated = true;
          break;
        }
        zs.avail_in = uInt(std::min<std::size_t>(size - used, 1u << 30));
      }
      continue;
    }
    if (st == Z_BUF_ERROR) {  // no progress possible: input exhausted
      out.truncated = true;
      break;
    }
    inflateEnd(&zs);
    throw InputError(name, "", std::string("corrupt gzip data (") + (zs.msg ? zs.msg : "zlib error") + ")");
  }
  inflateEnd(&zs);
  if (out.truncated) cut_to_last_line(out.text);
  return out;
}

}  // namespace

TextFile text_from_bytes(const std::string& name, const std::uint8_t* data, std::size_t size, std::uint64_t max_bytes) {
  if (is_gzip(data, size)) return inflate_all(name, data, size, max_bytes);
  if (size > max_bytes) throw InputError(name, "", "larger than " + std::to_string(max_bytes >> 20) + " MiB");
  TextFile out;
  out.text.assign(reinterpret_cast<const char*>(data), size);
  return out;
}

TextFile read_text_file(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "file not found (or not a file)");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string raw;
  char buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) {
    raw.append(buf, n);
    if (raw.size() > max_bytes) {
      std::fclose(f);
      throw InputError(path, "", "larger than " + std::to_string(max_bytes >> 20) + " MiB");
    }
  }
  const bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) throw InputError(path, "", "read error");
  return text_from_bytes(path, reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size(), max_bytes);
}

void write_gzip_file(const std::string& path, const std::string& text, int level) {
  const std::string mode = "wb" + std::to_string(std::clamp(level, 1, 9));
  gzFile g = gzopen(path.c_str(), mode.c_str());
  if (!g) throw RuntimeError(path + ": cannot write");
  std::size_t done = 0;
  while (done < text.size()) {
    const unsigned n = unsigned(std::min<std::size_t>(text.size() - done, 1u << 30));
    if (gzwrite(g, text.data() + done, n) != int(n)) {
      gzclose(g);
      throw RuntimeError(path + ": gzip write failed");
    }
    done += n;
  }
  if (gzclose(g) != Z_OK) throw RuntimeError(path + ": gzip close failed");
}

}  // namespace tagalong::io
