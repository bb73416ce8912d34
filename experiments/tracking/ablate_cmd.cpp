// `tagalong ablate`: every cue subset over every log, then the merged table.
#include <CLI/CLI.hpp>
#include <iostream>

#include "core/command.hpp"
#include "experiments/paths.hpp"
#include "experiments/tracking/ablation.hpp"

namespace tagalong {
namespace {

struct AblateCmd {
  std::string logs, config, out = "ablate-out", model;  // config "": ablation::default_config()
  int threads = 0;
  bool json = false;
  std::size_t stop_after = 0;
};

int run_ablate(const AblateCmd& c) {
  ablation::Options o;
  o.logs_dir = c.logs;
  o.out_dir = c.out;
  o.model = c.model;
  o.threads = c.threads > 0 ? c.threads : default_threads();
  o.stop_after = c.stop_after;
  // Not a path relative to the working directory: ablate run from anywhere
  // (or installed, without the source tree) finds the same default.
  o = ablation::options_from_config(c.config.empty() ? ablation::default_config() : c.config, o);
  const auto st = ablation::run_batch(o);
  std::string md;
  const auto j = ablation::merge(o, &md);
  std::cerr << "ablate: " << st.pairs << " pairs, " << st.run << " run, " << st.skipped << " already done, "
            << st.failed << " failed this run" << (o.model.empty() ? " (no --model: subsets with H fail)" : "")
            << "\n";
  if (c.json) std::cout << j.dump(2) << "\n";
  else std::cout << md << "\nwrote " << c.out << "/ablation.csv, ablation.md, by_family.csv, ablation.json\n";
  return 0;
}

CommandRegistrar reg{"ablate", "Run every cue subset over every log and merge the table (resumable)",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<AblateCmd>();
                       sub.add_option("--logs", c->logs, "Folder of HDF5 logs (e.g. tagalong simulate --suite)")->required();
                       sub.add_option("--config", c->config,
                                      "Ablation config (base tracker config + section ablation; default: the source "
                                      "tree's configs/ablation.yaml, or the paper's defaults without it)");
                       sub.add_option("--out", c->out, "Output folder (results/ holds one file per log and subset)")
                           ->capture_default_str();
                       sub.add_option("--model", c->model, "Boosted HOG classifier; without it subsets with H fail");
                       sub.add_option("--threads", c->threads, "Worker threads over (log, subset) pairs (default: all cores)")->check(CLI::NonNegativeNumber);
                       sub.add_flag("--json", c->json, "Print the merged table as JSON");
                       sub.add_option("--stop-after", c->stop_after, "Testing: exit abruptly after N pairs, as a kill would")
                           ->group("");
                       return [c] { return run_ablate(*c); };
                     }};

}  // namespace
}  // namespace tagalong
