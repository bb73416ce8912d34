#pragma once
// `tagalong demo` runs the whole pipeline as a list of stages that modules add
// themselves (classifier, simulation, tracking, mapping, planning). A stage
// registers from a _cmd.cpp file with a DemoStageRegistrar; stages run in
// ascending `order` and share artifacts (paths by name) through the context.
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace tagalong {

struct DemoContext {
  std::string out_dir;      // everything the demo writes goes below here
  std::string data_dir;     // ../shared/data or the user's --data; may not exist
  int threads = 1;
  std::uint64_t seed = 1;
  bool quick = false;       // smaller sizes, for the end-to-end test
  std::map<std::string, std::string> artifacts;  // e.g. "model" -> path
  std::ostream* report = nullptr;  // Markdown report body
};

struct DemoStage {
  int order;
  std::string name;
  std::function<void(DemoContext&)> run;
};

std::vector<DemoStage>& demo_stages();

struct DemoStageRegistrar {
  DemoStageRegistrar(int order, std::string name, std::function<void(DemoContext&)> run) {
    demo_stages().push_back({order, std::move(name), std::move(run)});
  }
};

}  // namespace tagalong
