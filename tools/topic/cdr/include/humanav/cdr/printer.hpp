#pragma once
// Prints a decoded value YAML-like, the way `humanav topic echo` shows samples:
//
//   header:
//     stamp_ns: 1712345678000000000
//     frame_id: "test_pattern"
//     seq: 42
//   encoding: "rgb8"
//   data: [255, 0, 0, 255, 0, 0, 255, 0, ... (921600 items)]
//
// Long lists show their first `max_items` elements; lists of structs are YAML block lists.

#include <humanav/cdr/value.hpp>

#include <cstddef>
#include <iosfwd>
#include <string>

namespace humanav::cdr {

struct PrintOptions {
  size_t max_items = 8;  // elements shown per list before "... (N items)"; 0 shows all
  bool arrays = true;    // false: every sequence and array only as "<sequence<uint8>, length N>"
};

void print_yaml(std::ostream& out, const Value& value, const PrintOptions& options = {});
std::string to_yaml(const Value& value, const PrintOptions& options = {});

/// One scalar (number, boolean, string, enum) as it appears in the YAML output.
std::string format_scalar(const Value& value);

}  // namespace humanav::cdr
