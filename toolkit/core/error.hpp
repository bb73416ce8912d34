#pragma once
// Errors that cross module boundaries. The CLI maps InputError to exit code 2
// and every other exception to 1, so callers choose the type by whose fault it
// is: bad files, fields and usage are the user's (InputError); failures while
// computing on good input are ours or the machine's (RuntimeError).
#include <stdexcept>
#include <string>

namespace tagalong {

class InputError : public std::runtime_error {
 public:
  // file: the path the user gave (or "" when none); field: the key, dataset or
  // line that is wrong (or ""). The message reads "file: field: what".
  InputError(std::string file, std::string field, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string file_, field_, detail_;
};

class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tagalong
