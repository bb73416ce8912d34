#include "core/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace tagalong {

namespace fs = std::filesystem;

YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over) {
  if (!base || !base.IsMap() || !over || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    out[k] = (out[k] && out[k].IsMap() && kv.second.IsMap()) ? merge_yaml(out[k], kv.second)
                                                             : YAML::Clone(kv.second);
  }
  return out;
}

namespace {
YAML::Node load_with_base(const std::string& file, int depth) {
  if (depth > 16) throw InputError(file, "base", "base configs nest too deeply (a cycle?)");
  if (!fs::exists(file)) throw InputError(file, "", "config file not found");
  YAML::Node node;
  try {
    node = YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", std::string("cannot read YAML: ") + e.what());
  }
  if (node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw InputError(file, "", "top level must be a mapping of keys");
  if (node["base"]) {
    const fs::path base = fs::path(file).parent_path() / node["base"].as<std::string>();
    YAML::Node merged = merge_yaml(load_with_base(base.string(), depth + 1), node);
    merged.remove("base");
    return merged;
  }
  return node;
}
}  // namespace

ConfigReader ConfigReader::load(const std::string& file) { return ConfigReader(load_with_base(file, 0), file); }

bool ConfigReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

ConfigReader ConfigReader::child(const std::string& key) const {
  if (!has(key)) return ConfigReader(YAML::Node(), file_, key_path(key));
  if (!node_[key].IsMap()) throw InputError(file_, key_path(key), "expected a mapping of keys");
  return ConfigReader(node_[key], file_, key_path(key));
}

void ConfigReader::allow_only(std::initializer_list<const char*> allowed) const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    const bool ok = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; });
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw InputError(file_, key_path(k), "unknown key (expected one of: " + list + ")");
    }
  }
}

std::vector<std::string> ConfigReader::keys() const {
  std::vector<std::string> out;
  if (node_ && node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

std::string ConfigReader::scalar_text(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "<list>";
  if (n.IsMap()) return "<mapping>";
  return "?";
}

}  // namespace tagalong
