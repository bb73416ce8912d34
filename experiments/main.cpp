// The tagalong executable: git-style subcommands gathered from the registry.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "core/command.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tagalong: person following and autonomous return, research toolkit"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");
  std::map<CLI::App*, tagalong::CommandRun> runs;
  auto& registry = tagalong::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& spec : registry) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    runs[sub] = spec.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  const std::string name = argc > 1 ? argv[1] : "";
  try {
    for (auto& [sub, run] : runs)
      if (sub->parsed()) return run();
  } catch (const tagalong::InputError& e) {
    std::cerr << "tagalong " << name << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tagalong " << name << ": failed: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
