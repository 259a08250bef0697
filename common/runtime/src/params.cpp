#include <humanav/runtime/params.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

namespace humanav::runtime {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else if constexpr (std::is_unsigned_v<T>) return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
  else return "a list of strings";
}

template <class T>
std::string to_text(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
  else if constexpr (std::is_arithmetic_v<T>) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
  } else {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + to_text(v[i]);
    return s + "]";
  }
}

std::string where(const YAML::Node& node) {
  auto mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

}  // namespace

ParamError::ParamError(std::string key, const std::string& message)
    : std::runtime_error("parameter '" + key + "': " + message), key_(std::move(key)) {}

Params::Params() : root_(YAML::NodeType::Map), source_("<defaults>") {}

Params Params::from_text(const std::string& yaml, const std::string& source) {
  Params p;
  p.source_ = source;
  try {
    YAML::Node root = YAML::Load(yaml);
    if (root.IsNull()) return p;
    if (!root.IsMap()) throw ParamError("<root>", source + " must be a YAML map of parameters");
    p.root_ = root;
  } catch (const YAML::Exception& e) {
    throw ParamError("<root>", source + " is not valid YAML: " + e.what());
  }
  return p;
}

Params Params::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParamError("<root>", "cannot read parameter file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return from_text(ss.str(), path);
}

void Params::set(const std::string& key, const std::string& yaml_value) {
  YAML::Node value;
  try {
    value = YAML::Load(yaml_value);
  } catch (const YAML::Exception& e) {
    throw ParamError(key, "value is not valid YAML: " + std::string(e.what()));
  }
  auto parts = split_key(key);
  if (parts.empty()) throw ParamError(key, "empty key");
  // yaml-cpp nodes are handles: walk by reassigning, creating maps on the way.
  std::vector<YAML::Node> chain{root_};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
    else if (!next.IsMap()) throw ParamError(key, "'" + parts[i] + "' is not a map");
    chain.push_back(chain.back()[parts[i]]);
  }
  chain.back()[parts.back()] = value;
}

// Recursion instead of reassigning a YAML::Node: operator= on a bound node writes into the tree.
static std::optional<YAML::Node> find_path(const YAML::Node& node, const std::vector<std::string>& parts, size_t i) {
  if (i == parts.size()) return node;
  if (!node.IsMap()) return std::nullopt;
  const YAML::Node child = node[parts[i]];
  if (!child.IsDefined()) return std::nullopt;
  return find_path(child, parts, i + 1);
}

std::optional<YAML::Node> Params::lookup(const std::string& key) const { return find_path(root_, split_key(key), 0); }

bool Params::has(const std::string& key) const { return lookup(key).has_value(); }

template <class T>
T Params::convert(const std::string& key, const YAML::Node& node) const {
  auto fail = [&]() -> ParamError {
    return ParamError(key, "expected " + type_name<T>() + " in " + source_ + where(node));
  };
  try {
    if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
      if (!node.IsSequence()) throw fail();
      T out;
      for (const auto& item : node) {
        if (!item.IsScalar()) throw fail();
        out.push_back(item.as<typename T::value_type>());
      }
      return out;
    } else {
      if (!node.IsScalar()) throw fail();
      if constexpr (std::is_same_v<T, double>) {
        double v = node.as<double>();
        if (!std::isfinite(v)) throw fail();
        return v;
      } else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        auto v = node.as<int64_t>();
        if (v < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
            (v > 0 && static_cast<uint64_t>(v) > static_cast<uint64_t>(std::numeric_limits<T>::max())))
          throw fail();
        return static_cast<T>(v);
      } else {
        return node.as<T>();
      }
    }
  } catch (const YAML::Exception&) {
    throw fail();
  }
}

void Params::declare(const std::string& key, const std::string& value, std::string_view description) {
  used_.insert(key);
  declared_.push_back(key + " = " + value + (description.empty() ? "" : "  # " + std::string(description)));
}

template <class T>
T Params::get(const std::string& key, const T& default_value, std::string_view description) {
  auto node = lookup(key);
  T value = (node && !node->IsNull()) ? convert<T>(key, *node) : default_value;
  declare(key, to_text(value), description);
  return value;
}

template <class T>
T Params::get_in_range(const std::string& key, const T& default_value, const T& min, const T& max,
                       std::string_view description) {
  T value = get<T>(key, default_value, description);
  if (value < min || value > max)
    throw ParamError(key, "value " + to_text(value) + " is outside [" + to_text(min) + ", " + to_text(max) + "]");
  return value;
}

std::string Params::get_choice(const std::string& key, const std::string& default_value,
                               const std::vector<std::string>& choices, std::string_view description) {
  auto value = get<std::string>(key, default_value, description);
  for (auto& c : choices)
    if (c == value) return value;
  throw ParamError(key, "value \"" + value + "\" is not one of " + to_text(choices));
}

template <class T>
T Params::require(const std::string& key, std::string_view description) {
  auto node = lookup(key);
  if (!node || node->IsNull()) throw ParamError(key, "required but missing in " + source_);
  T value = convert<T>(key, *node);
  declare(key, to_text(value), description);
  return value;
}

void Params::collect_keys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) const {
  for (const auto& kv : node) {
    auto key = prefix + kv.first.as<std::string>();
    // A map that is a declared parameter as a whole (none yet) would stop here; nested maps recurse.
    if (kv.second.IsMap() && !used_.count(key)) collect_keys(kv.second, key + ".", out);
    else out.push_back(key);
  }
}

void Params::check_all_used() const {
  std::vector<std::string> keys;
  collect_keys(root_, "", keys);
  for (auto& k : keys)
    if (!used_.count(k)) throw ParamError(k, "unknown parameter in " + source_);
}

std::vector<std::string> Params::describe() const { return declared_; }

template bool Params::get<bool>(const std::string&, const bool&, std::string_view);
template int Params::get<int>(const std::string&, const int&, std::string_view);
template int64_t Params::get<int64_t>(const std::string&, const int64_t&, std::string_view);
template uint32_t Params::get<uint32_t>(const std::string&, const uint32_t&, std::string_view);
template double Params::get<double>(const std::string&, const double&, std::string_view);
template std::string Params::get<std::string>(const std::string&, const std::string&, std::string_view);
template std::vector<double> Params::get<std::vector<double>>(const std::string&, const std::vector<double>&,
                                                              std::string_view);
template std::vector<std::string> Params::get<std::vector<std::string>>(const std::string&,
                                                                        const std::vector<std::string>&,
                                                                        std::string_view);
template int Params::get_in_range<int>(const std::string&, const int&, const int&, const int&, std::string_view);
template int64_t Params::get_in_range<int64_t>(const std::string&, const int64_t&, const int64_t&, const int64_t&,
                                               std::string_view);
template uint32_t Params::get_in_range<uint32_t>(const std::string&, const uint32_t&, const uint32_t&,
                                                 const uint32_t&, std::string_view);
template double Params::get_in_range<double>(const std::string&, const double&, const double&, const double&,
                                             std::string_view);
template std::string Params::require<std::string>(const std::string&, std::string_view);
template double Params::require<double>(const std::string&, std::string_view);
template int Params::require<int>(const std::string&, std::string_view);

}  // namespace humanav::runtime
