#include <humanav/cdr/decoder.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace humanav::cdr {
namespace {

constexpr size_t kEncapsulationSize = 4;

std::string describe_failure(const std::string& field, size_t offset, const std::string& problem) {
  return "cannot decode " + (field.empty() ? std::string("the sample") : field) + " at byte " +
         std::to_string(offset) + ": " + problem;
}

void reverse_each(uint8_t* bytes, size_t count, size_t element_size) {
  for (size_t i = 0; i < count; ++i) std::reverse(bytes + i * element_size, bytes + (i + 1) * element_size);
}

// Fewest bytes one value of `type` can occupy; bounds sequence lengths read from corrupt data
// before anything is allocated for them.
size_t min_serialized_size(const Type& type) {
  switch (type.kind) {
    case Type::Kind::primitive: return size_of(type.primitive);
    case Type::Kind::string:
    case Type::Kind::sequence:
    case Type::Kind::enumeration: return 4;
    case Type::Kind::array: return type.length * min_serialized_size(*type.element);
    case Type::Kind::structure: {
      size_t total = 0;
      for (const auto& m : type.structure->members) total += min_serialized_size(*m.type);
      return total;
    }
  }
  return 1;
}

// Reads one payload front to back. Offsets are relative to the payload (where XCDR1 alignment
// counts from) and reported relative to the whole sample.
class CdrReader {
 public:
  CdrReader(std::span<const uint8_t> payload, bool byte_swap) : data_(payload), swap_(byte_swap) {}

  Value read(const Type& type) {
    switch (type.kind) {
      case Type::Kind::primitive: return read_primitive(type);
      case Type::Kind::string: return Value(type, read_string(type));
      case Type::Kind::enumeration: return Value(type, uint64_t{read_scalar<uint32_t>("enum " + type.describe())});
      case Type::Kind::structure: return read_struct(type);
      case Type::Kind::sequence: return read_list(type, read_sequence_length(type));
      case Type::Kind::array: return read_list(type, type.length);
    }
    fail("unknown type kind");
  }

  size_t remaining() const { return data_.size() - pos_; }
  size_t position() const { return pos_; }
  [[noreturn]] void fail(const std::string& problem) const {
    throw DecodeError(path_text(), pos_ + kEncapsulationSize, problem);
  }

 private:
  struct PathPart {
    const std::string* member;  // nullptr for a list index
    size_t index;
  };

  Value read_struct(const Type& type) {
    Value::List members;
    members.reserve(type.structure->members.size());
    for (const auto& m : type.structure->members) {
      path_.push_back({&m.name, 0});
      members.push_back(read(*m.type));
      path_.pop_back();
    }
    return Value(type, std::move(members));
  }

  uint32_t read_sequence_length(const Type& type) {
    uint32_t count = read_scalar<uint32_t>("the length of " + type.describe());
    if (type.length && count > type.length)
      fail("sequence length " + std::to_string(count) + " exceeds its bound " + std::to_string(type.length));
    size_t min_element = std::max<size_t>(1, min_serialized_size(*type.element));
    if (count > remaining() / min_element)
      fail("sequence length " + std::to_string(count) + " of " + type.describe() + " needs at least " +
           std::to_string(count * min_element) + " bytes, only " + std::to_string(remaining()) + " are left");
    return count;
  }

  Value read_list(const Type& type, size_t count) {
    const Type& element = *type.element;
    if (element.is_primitive()) return Value(type, read_primitive_array(element.primitive, count, type));
    Value::List items;
    items.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      path_.push_back({nullptr, i});
      items.push_back(read(element));
      path_.pop_back();
    }
    return Value(type, std::move(items));
  }

  PrimitiveArray read_primitive_array(Primitive element, size_t count, const Type& type) {
    PrimitiveArray array;
    array.element = element;
    array.count = count;
    if (count == 0) return array;  // Cyclone aligns only before a first element
    size_t size = size_of(element);
    align(size);
    const uint8_t* p = take(count * size, type.describe());
    array.bytes.assign(p, p + count * size);
    if (swap_ && size > 1) reverse_each(array.bytes.data(), count, size);
    return array;
  }

  Value read_primitive(const Type& type) {
    const std::string what = type.describe();
    switch (type.primitive) {
      case Primitive::boolean: return Value(type, read_scalar<uint8_t>(what) != 0);
      case Primitive::char8: return Value(type, int64_t{read_scalar<char>(what)});
      case Primitive::int8: return Value(type, int64_t{read_scalar<int8_t>(what)});
      case Primitive::uint8: return Value(type, uint64_t{read_scalar<uint8_t>(what)});
      case Primitive::int16: return Value(type, int64_t{read_scalar<int16_t>(what)});
      case Primitive::uint16: return Value(type, uint64_t{read_scalar<uint16_t>(what)});
      case Primitive::int32: return Value(type, int64_t{read_scalar<int32_t>(what)});
      case Primitive::uint32: return Value(type, uint64_t{read_scalar<uint32_t>(what)});
      case Primitive::int64: return Value(type, read_scalar<int64_t>(what));
      case Primitive::uint64: return Value(type, read_scalar<uint64_t>(what));
      case Primitive::float32: return Value(type, double{read_scalar<float>(what)});
      case Primitive::float64: return Value(type, read_scalar<double>(what));
    }
    fail("unknown primitive");
  }

  std::string read_string(const Type& type) {
    uint32_t length = read_scalar<uint32_t>("the length of a string");
    if (length == 0) return {};  // not valid CDR (the NUL is counted), but harmless to accept
    if (length > remaining())
      fail("string length " + std::to_string(length) + " exceeds the " + std::to_string(remaining()) +
           " bytes left");
    if (type.length && length - 1 > type.length)
      fail("string of " + std::to_string(length - 1) + " characters exceeds its bound " + std::to_string(type.length));
    const uint8_t* p = take(length, "a string");
    if (p[length - 1] != 0) fail("string is not NUL-terminated");
    return std::string(reinterpret_cast<const char*>(p), length - 1);
  }

  template <class T>
  T read_scalar(const std::string& what) {
    align(sizeof(T));
    T v;
    std::memcpy(&v, take(sizeof(T), what), sizeof(T));
    if (swap_ && sizeof(T) > 1) reverse_each(reinterpret_cast<uint8_t*>(&v), 1, sizeof(T));
    return v;
  }

  void align(size_t alignment) {
    size_t aligned = (pos_ + alignment - 1) / alignment * alignment;
    if (aligned > data_.size()) take(aligned - pos_, "alignment padding");
    pos_ = aligned;
  }

  const uint8_t* take(size_t n, const std::string& what) {
    if (n > remaining())
      fail("truncated: " + what + " needs " + std::to_string(n) + " bytes but the sample ends at byte " +
           std::to_string(data_.size() + kEncapsulationSize));
    const uint8_t* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }

  std::string path_text() const {
    std::string text;
    for (const auto& part : path_) {
      if (part.member) text += (text.empty() ? "" : ".") + *part.member;
      else text += "[" + std::to_string(part.index) + "]";
    }
    return text;
  }

  std::span<const uint8_t> data_;
  bool swap_;
  size_t pos_ = 0;
  std::vector<PathPart> path_;
};

bool host_is_little_endian() {
  const uint16_t probe = 1;
  uint8_t first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

// Returns whether the payload is little endian.
bool read_encapsulation(std::span<const uint8_t> cdr) {
  if (cdr.size() < kEncapsulationSize)
    throw DecodeError("", 0, "truncated: " + std::to_string(cdr.size()) + " bytes, less than the 4-byte encapsulation header");
  if (cdr[0] == 0 && (cdr[1] == 0 || cdr[1] == 1)) return cdr[1] == 1;
  char id[8];
  std::snprintf(id, sizeof id, "%02x %02x", cdr[0], cdr[1]);
  std::string why = (cdr[0] == 0 && cdr[1] >= 2 && cdr[1] <= 0x0b)
                        ? " (parameter list or XCDR2: only plain XCDR1, 00 00 / 00 01, is supported)"
                        : " (not CDR)";
  throw DecodeError("", 0, std::string("unsupported encapsulation ") + id + why);
}

}  // namespace

DecodeError::DecodeError(std::string field, size_t offset, const std::string& problem)
    : std::runtime_error(describe_failure(field, offset, problem)), field_(std::move(field)), offset_(offset) {}

Value decode(const StructType& type, std::span<const uint8_t> cdr) {
  bool little = read_encapsulation(cdr);
  CdrReader reader(cdr.subspan(kEncapsulationSize), little != host_is_little_endian());
  Value value = reader.read(*type.type);
  // Cyclone pads the payload to a multiple of 4; more left over means the schema is not the writer's.
  if (reader.remaining() > 3)
    reader.fail(std::to_string(reader.remaining()) + " bytes are left after the last member of " + type.name +
                " (does the schema match the writer's type?)");
  return value;
}

}  // namespace humanav::cdr
