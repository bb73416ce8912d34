// `tagalong demo`: the whole pipeline on the embedded defaults (or on the real
// data where ../shared/data is present), writing a Markdown report.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/demo_stage.hpp"
#include "experiments/paths.hpp"

namespace tagalong {
namespace {

struct DemoOptions {
  std::string out = "demo-out";
  std::string data;
  int threads = 0;
  std::uint64_t seed = 1;
  bool quick = false;
  std::vector<std::string> only;
};

int run_demo(const DemoOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out);
  DemoContext ctx;
  ctx.out_dir = o.out;
  ctx.data_dir = o.data.empty() ? default_data_dir() : o.data;
  ctx.threads = o.threads > 0 ? o.threads : default_threads();
  ctx.seed = o.seed;
  ctx.quick = o.quick;
  std::ostringstream body;
  ctx.report = &body;

  auto stages = demo_stages();
  std::sort(stages.begin(), stages.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  std::ostringstream summary;
  for (const auto& st : stages) {
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), st.name) == o.only.end()) continue;
    std::cerr << "[demo] " << st.name << "...\n";
    const auto t0 = std::chrono::steady_clock::now();
    // A stage that sets the report's number format (precision, fixed) must
    // not change how the next stage's numbers print.
    std::ios saved(nullptr);
    saved.copyfmt(body);
    st.run(ctx);
    body.copyfmt(saved);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary << "| " << st.name << " | " << s << " s |\n";
  }
  const std::string report_path = (fs::path(o.out) / "report.md").string();
  std::ofstream rep(report_path);
  rep << "# tagalong demo report\n\n"
      << "Data: " << (fs::exists(ctx.data_dir) ? ctx.data_dir : std::string("embedded defaults (no ../shared/data)"))
      << "; threads " << ctx.threads << "; seed " << ctx.seed << (ctx.quick ? "; quick" : "") << "\n\n"
      << "| stage | time |\n|---|---|\n" << summary.str() << "\n" << body.str();
  if (!rep) throw RuntimeError("cannot write " + report_path);
  std::cout << "report: " << report_path << "\n";
  return 0;
}

CommandRegistrar reg{"demo", "Run the whole pipeline on the embedded default and write a report",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<DemoOptions>();
                       sub.add_option("--out", o->out, "Output folder")->capture_default_str();
                       sub.add_option("--data", o->data, "Shared data folder (default: ../shared/data if present)");
                       sub.add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
                       sub.add_option("--seed", o->seed, "Seed for every random choice")->capture_default_str();
                       sub.add_flag("--quick", o->quick, "Smaller sizes (used by the end-to-end test)");
                       sub.add_option("--only", o->only, "Run only these stages");
                       return [o] { return run_demo(*o); };
                     }};

}  // namespace
}  // namespace tagalong
