// `tagalong bench-io`: the two figures of the io issue, each beside its
// target and a naive baseline measured in the same run:
//   - reading carmen/freiburg-079-corrected.log.gz (4,791 scans) in < 1 s,
//     against a std::istringstream parse of the same text;
//   - iterating an HDF5 log at >= 100,000 scans/s, against one hyperslab
//     read per scan.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <iostream>
#include <ctime>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "io/h5_file.hpp"
#include "io/log_hdf5.hpp"
#include "io/log_reader.hpp"
#include "io/text_file.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

struct BenchOptions {
  std::string data;
  int repeats = 3;
  bool json = false;
};

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a;
  in >> a;
  return a.empty() ? "?" : a;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <typename F>
double best_of(int n, F&& f) {
  double best = 1e300;
  for (int i = 0; i < std::max(1, n); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

std::string find_data(const std::string& given) {
  std::vector<fs::path> c;
  if (!given.empty()) c.emplace_back(given);
  if (const char* e = std::getenv("TAGALONG_DATA")) c.emplace_back(e);
  c.emplace_back("../shared/data");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    c.push_back(exe.parent_path() / ".." / ".." / "shared" / "data");
    c.push_back(exe.parent_path() / ".." / "shared" / "data");
  }
  for (const auto& p : c)
    if (fs::exists(p / "carmen" / "freiburg-079-corrected.log.gz")) return (p / "carmen" / "freiburg-079-corrected.log.gz").string();
  if (!given.empty()) throw InputError(given, "", "no carmen/freiburg-079-corrected.log.gz under it");
  return "";
}

// Stand-in with the same shape (4,791 scans of 360 beams, ODOM between),
// used where the shared data is absent.
std::string make_standin(const fs::path& dir) {
  const std::string path = (dir / "standin-freiburg.log.gz").string();
  std::ostringstream s;
  for (int k = 0; k < 4791; ++k) {
    s << "FLASER 360";
    for (int i = 0; i < 360; ++i) s << ' ' << 1.0 + 0.01 * ((k * 7 + i * 13) % 500);
    s << ' ' << k * 0.01 << " 0 0 " << k * 0.01 << " 0 0 " << 1000 + k * 0.2 << " host 0\n";
    s << "ODOM " << k * 0.01 << " 0 0 0 0 0 0 host 0\nODOM " << k * 0.01 + 0.005 << " 0 0 0.3 0 0 "
      << 1000 + k * 0.2 + 0.1 << " host 0\n";
  }
  io::write_gzip_file(path, s.str());
  return path;
}

// Baseline parse: every line through std::istringstream, as a first reader
// would be written.
std::size_t naive_parse(const std::string& text) {
  std::istringstream in(text);
  std::string line, type;
  std::size_t scans = 0;
  double sum = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    ls >> type;
    if (type != "FLASER") continue;
    int n = 0;
    ls >> n;
    for (int i = 0; i < n; ++i) {
      double r;
      ls >> r;
      sum += r;
    }
    ++scans;
  }
  return scans + (sum < 0 ? 1 : 0);
}

int run_bench(const BenchOptions& o) {
  std::string carmen = find_data(o.data);
  const fs::path tmp = fs::temp_directory_path() / ("tagalong-bench-io-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{tmp};
  const bool standin = carmen.empty();
  if (standin) carmen = make_standin(tmp);

  Log log;
  const double t_read = best_of(o.repeats, [&] { log = io::read_carmen(carmen); });
  const std::string text = io::read_text_file(carmen).text;
  std::size_t naive_scans = 0;
  const double t_naive = best_of(1, [&] { naive_scans = naive_parse(text); });
  const double t_gunzip = best_of(o.repeats, [&] { io::read_text_file(carmen); });

  const std::string h5 = (tmp / "log.h5").string();
  io::write_log_hdf5(log, h5);
  const std::size_t n = log.scans.size();
  // Iterate whole passes until at least ~1 s has gone by.
  std::size_t frames = 0;
  double beam_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_s();
  double t_iter = 0;
  do {
    auto src = io::open_log_hdf5(h5);
    LogFrame f;
    while (src->next(f)) {
      ++frames;
      beam_sum += f.scan.ranges_m.empty() ? 0 : f.scan.ranges_m[0];
    }
    t_iter = seconds_since(t0);
  } while (t_iter < 1.0);
  const double rate = double(frames) / t_iter;
  const double cpu_rate = double(frames) / std::max(1e-9, thread_cpu_s() - c0);
  // Baseline: one hyperslab read per scan (ranges only), over one pass.
  const auto file = h5::File::open(h5);
  const auto off = file.read<std::uint64_t>("/scan/beam_offset");
  const auto cnt = file.read<std::uint32_t>("/scan/beam_count");
  const std::size_t nb = std::min<std::size_t>(n, 2000);
  const double t_naive_iter = best_of(1, [&] {
    for (std::size_t k = 0; k < nb; ++k) beam_sum += file.read_rows<float>("/scan/ranges_m", off[k], cnt[k])[0];
  });
  const double naive_rate = double(nb) / t_naive_iter;

  const std::string what = standin ? "stand-in (4,791 x 360, shared data absent)" : carmen;
  if (o.json) {
    nlohmann::json j = {{"carmen_file", what},
                        {"carmen_scans", log.scans.size()},
                        {"carmen_read_s", t_read},
                        {"carmen_read_target_s", 1.0},
                        {"carmen_gunzip_only_s", t_gunzip},
                        {"carmen_naive_istringstream_s", t_naive},
                        {"hdf5_scans_per_s", rate},
                        {"hdf5_scans_per_cpu_s", cpu_rate},
                        {"load_average", load_average()},
                        {"hdf5_target_scans_per_s", 100000},
                        {"hdf5_naive_per_scan_read_scans_per_s", naive_rate},
                        {"hdf5_file_bytes", fs::file_size(h5)}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(3) << "bench-io on " << what << " (best of " << o.repeats
            << "; the machine may be shared: times are wall clock)\n\n"
            << "| figure | measured | target | baseline (same run) |\n|---|---|---|---|\n"
            << "| read CARMEN log, " << log.scans.size() << " scans | " << t_read << " s | < 1 s | istringstream parse "
            << t_naive << " s (" << naive_scans << " scans; gunzip alone " << t_gunzip << " s) |\n"
            << std::setprecision(0) << "| iterate HDF5 log | " << rate << " scans/s (" << cpu_rate
            << " per CPU second) | >= 100000 scans/s | one hyperslab per scan " << naive_rate << " scans/s |\n"
            << "\nload average " << load_average() << " on " << std::thread::hardware_concurrency() << " cores"
            << "\nHDF5 log: " << fs::file_size(h5) / 1024 << " KiB for " << n << " scans"
            << (beam_sum < -1 ? " " : "") << "\n";
  return 0;
}

const CommandRegistrar reg{"bench-io", "Time CARMEN reading and HDF5 log iteration against their targets",
                           [](CLI::App& sub) {
                             auto o = std::make_shared<BenchOptions>();
                             sub.add_option("--data", o->data, "shared data folder (default: $TAGALONG_DATA, ../shared/data)");
                             sub.add_option("--repeats", o->repeats, "runs per timing, best kept")->check(CLI::Range(1, 100));
                             sub.add_flag("--json", o->json, "print JSON");
                             return [o] { return run_bench(*o); };
                           }};

}  // namespace
}  // namespace tagalong
