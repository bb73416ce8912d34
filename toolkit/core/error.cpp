#include "core/error.hpp"

namespace tagalong {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& what) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!field.empty()) out += field + ": ";
  return out + what;
}
}  // namespace

InputError::InputError(std::string file, std::string field, const std::string& what)
    : std::runtime_error(compose(file, field, what)),
      file_(std::move(file)),
      field_(std::move(field)),
      detail_(what) {}

}  // namespace tagalong
