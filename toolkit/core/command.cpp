#include "core/command.hpp"

namespace tagalong {

std::vector<CommandSpec>& command_registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

}  // namespace tagalong
