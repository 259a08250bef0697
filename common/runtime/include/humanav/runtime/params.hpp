#pragma once
// Typed component parameters from YAML, with defaults in code and validation:
// an unknown key, an ill-typed value or a value out of range is a ParamError naming the key.
// Nested maps are addressed with dots: "camera.fx".

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::runtime {

class ParamError : public std::runtime_error {
 public:
  ParamError(std::string key, const std::string& message);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

class Params {
 public:
  Params();
  /// Loads a YAML map from a file; `source` names it in errors.
  static Params from_file(const std::string& path);
  static Params from_text(const std::string& yaml, const std::string& source = "<text>");

  /// Sets key=value (value parsed as YAML), as --set does on the command line.
  void set(const std::string& key, const std::string& yaml_value);

  /// The value of `key` or `default_value` when absent; throws ParamError when ill-typed.
  template <class T>
  T get(const std::string& key, const T& default_value, std::string_view description = "");
  /// Like get(), and the value must lie within [min, max].
  template <class T>
  T get_in_range(const std::string& key, const T& default_value, const T& min, const T& max,
                 std::string_view description = "");
  /// A string that must be one of `choices`.
  std::string get_choice(const std::string& key, const std::string& default_value,
                         const std::vector<std::string>& choices, std::string_view description = "");
  /// A value without a default: ParamError when absent.
  template <class T>
  T require(const std::string& key, std::string_view description = "");
  bool has(const std::string& key) const;

  /// Throws ParamError for the first key present in the YAML that no get() asked for.
  void check_all_used() const;
  /// One line per declared parameter: key, value, description (for --help-params and logs).
  std::vector<std::string> describe() const;
  const std::string& source() const { return source_; }

 private:
  std::optional<YAML::Node> lookup(const std::string& key) const;
  template <class T>
  T convert(const std::string& key, const YAML::Node& node) const;
  void declare(const std::string& key, const std::string& value, std::string_view description);
  void collect_keys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) const;

  YAML::Node root_;
  std::string source_;
  std::set<std::string> used_;
  std::vector<std::string> declared_;
};

extern template bool Params::get<bool>(const std::string&, const bool&, std::string_view);
extern template int Params::get<int>(const std::string&, const int&, std::string_view);
extern template int64_t Params::get<int64_t>(const std::string&, const int64_t&, std::string_view);
extern template uint32_t Params::get<uint32_t>(const std::string&, const uint32_t&, std::string_view);
extern template double Params::get<double>(const std::string&, const double&, std::string_view);
extern template std::string Params::get<std::string>(const std::string&, const std::string&, std::string_view);
extern template std::vector<double> Params::get<std::vector<double>>(const std::string&, const std::vector<double>&,
                                                                     std::string_view);
extern template std::vector<std::string> Params::get<std::vector<std::string>>(const std::string&,
                                                                               const std::vector<std::string>&,
                                                                               std::string_view);
extern template int Params::get_in_range<int>(const std::string&, const int&, const int&, const int&,
                                              std::string_view);
extern template int64_t Params::get_in_range<int64_t>(const std::string&, const int64_t&, const int64_t&,
                                                      const int64_t&, std::string_view);
extern template uint32_t Params::get_in_range<uint32_t>(const std::string&, const uint32_t&, const uint32_t&,
                                                        const uint32_t&, std::string_view);
extern template double Params::get_in_range<double>(const std::string&, const double&, const double&,
                                                    const double&, std::string_view);
extern template std::string Params::require<std::string>(const std::string&, std::string_view);
extern template double Params::require<double>(const std::string&, std::string_view);
extern template int Params::require<int>(const std::string&, std::string_view);

}  // namespace humanav::runtime
