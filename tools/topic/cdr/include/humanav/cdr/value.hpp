#pragma once
// A decoded sample: a tree of values that follows the schema's types. Structs hold their members
// in declaration order (names come from the StructType); sequences and arrays of primitives keep
// their elements as one packed host-order buffer, so a 921,600-byte image stays one allocation.
//
//   cdr::Value v = cdr::decode(image_struct, bytes);
//   v["header"]["seq"].as_uint();         v["data"].to_vector<uint8_t>();
//   v.select("header.frame_id").as_string();

#include <humanav/cdr/schema.hpp>

#include <concepts>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace humanav::cdr {

/// A field path that does not exist, or an access of the wrong kind (as_string on a number, ...).
class PathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Elements of a sequence or array of a primitive type, in host byte order.
struct PrimitiveArray {
  Primitive element = Primitive::uint8;
  size_t count = 0;
  std::vector<uint8_t> bytes;  // count * size_of(element)

  template <class T>
  T at(size_t i) const {
    T v;
    std::memcpy(&v, bytes.data() + i * sizeof(T), sizeof(T));
    return v;
  }
};

class Value {
 public:
  using List = std::vector<Value>;
  // bool | int64 (signed, char) | uint64 (unsigned, octet, enum) | double (float, double) | string
  // | List (struct members, or elements of non-primitive type) | PrimitiveArray
  using Storage = std::variant<bool, int64_t, uint64_t, double, std::string, List, PrimitiveArray>;

  Value(const Type& type, Storage data) : type_(&type), data_(std::move(data)) {}

  const Type& type() const { return *type_; }
  bool is_struct() const { return type_->kind == Type::Kind::structure; }
  bool is_list() const { return type_->is_list(); }

  // --- scalars (throw PathError when the value has another kind) ---
  bool as_bool() const;
  int64_t as_int() const;     // int8..int64, char
  uint64_t as_uint() const;   // uint8..uint64, octet, enum value
  double as_double() const;   // float, double
  const std::string& as_string() const;
  /// Name of an enum value; empty when the value is no enumerator of its enum.
  std::string_view enumerator() const;

  // --- structs ---
  const Value& member(std::string_view name) const;
  const Value& operator[](std::string_view name) const { return member(name); }
  const Value& operator[](const char* name) const { return member(name); }
  const List& members() const;

  // --- sequences and arrays ---
  size_t size() const;
  bool holds_primitives() const { return std::holds_alternative<PrimitiveArray>(data_); }
  /// Elements of non-primitive type (strings, structs, enums, nested lists).
  const List& elements() const;
  const Value& at(size_t index) const;
  template <std::integral I>  // a template so that v[0] is not taken for v[(const char*)0]
  const Value& operator[](I index) const {
    return at(static_cast<size_t>(index));
  }
  const PrimitiveArray& primitives() const;
  /// Copies primitive elements out; T must match the element type (uint8_t for octet, float, ...).
  template <class T>
  std::vector<T> to_vector() const;
  /// Element i as a standalone value (works for every list kind).
  Value element(size_t index) const;

  /// The part at `path`: members separated by '.', list elements by [i] ("poses[2].x").
  Value select(std::string_view path) const;

 private:
  [[noreturn]] void wrong_kind(const char* wanted) const;
  void check_primitive_element(size_t size, bool is_float, const char* wanted) const;

  const Type* type_;
  Storage data_;
};

/// Checks a field path against the types of `root` before any data arrives; returns the type at
/// the end of the path or throws PathError naming the members that exist.
const Type& resolve_path(const StructType& root, std::string_view path);

template <class T>
std::vector<T> Value::to_vector() const {
  check_primitive_element(sizeof(T), std::is_floating_point_v<T>, "a list of that element type");
  const auto& p = primitives();
  std::vector<T> out(p.count);
  if (p.count) std::memcpy(out.data(), p.bytes.data(), p.bytes.size());
  return out;
}

}  // namespace humanav::cdr
