#pragma once
// Reading option structs from YAML. Every module's options struct has defaults
// equal to the paper's parameters and a from_yaml(ConfigReader) that overrides
// the fields present. Errors name the file and the dotted key path.
#include <initializer_list>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "core/error.hpp"

namespace tagalong {

class ConfigReader {
 public:
  ConfigReader() = default;
  ConfigReader(YAML::Node node, std::string file, std::string path = "")
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // Loads a YAML file. A top-level `base: other.yaml` (relative to this file)
  // is loaded first and this file's keys are merged over it, recursively.
  static ConfigReader load(const std::string& file);
  // An empty config (all defaults), for callers without a file.
  static ConfigReader empty(const std::string& what = "<defaults>") { return ConfigReader(YAML::Node(), what); }

  bool defined() const { return node_ && node_.IsDefined() && !node_.IsNull(); }
  bool has(const std::string& key) const;
  // The sub-section `key`; an absent one reads as empty (defaults kept).
  ConfigReader child(const std::string& key) const;
  // Overrides `out` if `key` is present; a value of the wrong type is an
  // InputError naming file and key path.
  template <typename T>
  void get(const std::string& key, T& out) const {
    if (!has(key)) return;
    try {
      out = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(file_, key_path(key), "cannot read value '" + scalar_text(key) + "'");
    }
  }
  template <typename T>
  T get_or(const std::string& key, T fallback) const {
    get(key, fallback);
    return fallback;
  }
  // Throws InputError for any key of this section not in `allowed`.
  void allow_only(std::initializer_list<const char*> allowed) const;
  std::vector<std::string> keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, key_path(key), what);
  }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string scalar_text(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Deep merge: keys of `over` replace or recurse into those of `base`.
YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over);

}  // namespace tagalong
