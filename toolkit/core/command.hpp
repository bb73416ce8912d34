#pragma once
// Subcommand registration for the single `tagalong` executable. Each command
// lives beside its code in a file ending _cmd.cpp that holds one static
// CommandRegistrar; main() builds the CLI11 app from the registry.
//
//   static tagalong::CommandRegistrar reg{"info", "Print counts and ranges of a log or map",
//     [](CLI::App& sub) {
//       auto opts = std::make_shared<InfoOptions>();
//       sub.add_option("file", opts->file)->required();
//       return [opts] { return run_info(*opts); };   // returns the exit code
//     }};
//
// Throw InputError for bad input (exit 2) and anything else for runtime
// failures (exit 1); main prints one line naming the cause.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tagalong {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App&)>;

struct CommandSpec {
  std::string name, description;
  CommandSetup setup;
};

std::vector<CommandSpec>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace tagalong
