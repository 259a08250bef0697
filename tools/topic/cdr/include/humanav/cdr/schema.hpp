#pragma once
// The types of an OMG IDL text, as far as humanav's idl/ uses the language: modules, structs,
// enums, typedefs, the integer/float/boolean/char/octet primitives, string, sequence<T> and
// fixed arrays. Annotations are skipped except @key (remembered) and @value (enumerators).
//
//   auto schema = cdr::Schema::parse(type_info.schema);
//   const cdr::StructType& image = schema.get_struct("humanav::msg::Image");

#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::cdr {

enum class Primitive { boolean, char8, int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64 };

/// Serialized size in bytes (also the XCDR1 alignment).
size_t size_of(Primitive p);
/// IDL spelling: boolean, char, int8, ..., float, double.
std::string_view name_of(Primitive p);

struct StructType;
struct EnumType;

struct Type {
  enum class Kind { primitive, string, sequence, array, structure, enumeration };

  Kind kind = Kind::primitive;
  Primitive primitive = Primitive::uint8;  // kind == primitive
  const Type* element = nullptr;           // sequence, array
  uint32_t length = 0;                     // array: element count; string, sequence: bound (0 = none)
  const StructType* structure = nullptr;   // kind == structure
  const EnumType* enumeration = nullptr;   // kind == enumeration

  bool is_primitive() const { return kind == Kind::primitive; }
  bool is_list() const { return kind == Kind::sequence || kind == Kind::array; }
  /// IDL-like spelling: "uint32", "sequence<uint8>", "double[36]", "humanav::msg::Pose".
  std::string describe() const;
};

struct Member {
  std::string name;
  const Type* type = nullptr;
  bool key = false;
};

struct StructType {
  std::string name;  // scoped, e.g. humanav::msg::Header
  std::vector<Member> members;
  const Type* type = nullptr;  // the Type that names this struct

  /// The member of that name, or nullptr.
  const Member* find(std::string_view member) const;
  /// "stamp_ns, frame_id, seq" (for error messages).
  std::string member_names() const;
};

struct Enumerator {
  std::string name;
  uint32_t value = 0;
};

struct EnumType {
  std::string name;  // scoped
  std::vector<Enumerator> enumerators;

  /// The enumerator with that value, or nullptr.
  const Enumerator* find(uint32_t value) const;
};

/// A malformed or unsupported IDL text; what() names the line.
class SchemaError : public std::runtime_error {
 public:
  SchemaError(int line, const std::string& message);
  int line() const { return line_; }

 private:
  int line_;
};

class Schema {
 public:
  /// Parses a self-contained IDL text (TypeInfo::schema); throws SchemaError.
  static Schema parse(std::string_view idl);

  Schema() = default;
  Schema(Schema&&) noexcept = default;  // deque elements keep their addresses when moved
  Schema& operator=(Schema&&) noexcept = default;
  Schema(const Schema&) = delete;
  Schema& operator=(const Schema&) = delete;

  /// The struct of that scoped name ("humanav::msg::Image", a leading "::" is allowed), or nullptr.
  const StructType* find_struct(std::string_view scoped_name) const;
  /// Like find_struct but throws SchemaError naming the structs that exist.
  const StructType& get_struct(std::string_view scoped_name) const;
  /// Scoped names of every struct, in definition order.
  std::vector<std::string> struct_names() const;

 private:
  friend class Parser;

  std::deque<Type> types_;
  std::deque<StructType> structs_;
  std::deque<EnumType> enums_;
  std::map<std::string, const Type*, std::less<>> named_;  // scoped name -> struct, enum or typedef
};

}  // namespace humanav::cdr
