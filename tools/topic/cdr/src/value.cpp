#include <humanav/cdr/value.hpp>

#include <charconv>
#include <optional>

namespace humanav::cdr {
namespace {

// One step of a field path: a member name or a list index.
struct PathStep {
  std::string name;   // empty for an index
  size_t index = 0;
};

std::vector<PathStep> parse_path(std::string_view path) {
  std::vector<PathStep> steps;
  size_t i = 0;
  auto bad = [&](const std::string& why) -> PathError {
    return PathError("bad field path '" + std::string(path) + "': " + why);
  };
  if (path.empty()) throw bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      size_t close = path.find(']', i);
      if (close == std::string_view::npos) throw bad("missing ']'");
      PathStep step;
      auto [end, ec] = std::from_chars(path.data() + i + 1, path.data() + close, step.index);
      if (ec != std::errc() || end != path.data() + close) throw bad("index must be a number");
      steps.push_back(step);
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    size_t end = path.find_first_of(".[", i);
    if (end == std::string_view::npos) end = path.size();
    if (end == i) throw bad("empty member name");
    steps.push_back({std::string(path.substr(i, end - i)), 0});
    i = end;
    if (i < path.size() && path[i] == '.') ++i;
  }
  return steps;
}

std::string prefix_text(std::string_view path_so_far) {
  return path_so_far.empty() ? "the sample" : "'" + std::string(path_so_far) + "'";
}

}  // namespace

void Value::wrong_kind(const char* wanted) const {
  throw PathError("value of type " + type_->describe() + " is not " + wanted);
}

bool Value::as_bool() const {
  if (auto* b = std::get_if<bool>(&data_)) return *b;
  wrong_kind("a boolean");
}

int64_t Value::as_int() const {
  if (auto* v = std::get_if<int64_t>(&data_)) return *v;
  wrong_kind("a signed integer");
}

uint64_t Value::as_uint() const {
  if (auto* v = std::get_if<uint64_t>(&data_)) return *v;
  wrong_kind("an unsigned integer or enum");
}

double Value::as_double() const {
  if (auto* v = std::get_if<double>(&data_)) return *v;
  wrong_kind("a floating-point number");
}

const std::string& Value::as_string() const {
  if (auto* v = std::get_if<std::string>(&data_)) return *v;
  wrong_kind("a string");
}

std::string_view Value::enumerator() const {
  if (type_->kind != Type::Kind::enumeration) wrong_kind("an enum");
  const Enumerator* e = type_->enumeration->find(static_cast<uint32_t>(as_uint()));
  return e ? std::string_view(e->name) : std::string_view();
}

const Value::List& Value::members() const {
  if (!is_struct()) wrong_kind("a struct");
  return std::get<List>(data_);
}

const Value& Value::member(std::string_view name) const {
  const auto& values = members();
  const auto& decl = type_->structure->members;
  for (size_t i = 0; i < decl.size(); ++i)
    if (decl[i].name == name) return values[i];
  throw PathError("no member '" + std::string(name) + "' in " + type_->structure->name + " (members: " +
                  type_->structure->member_names() + ")");
}

size_t Value::size() const {
  if (!is_list()) wrong_kind("a sequence or array");
  if (auto* p = std::get_if<PrimitiveArray>(&data_)) return p->count;
  return std::get<List>(data_).size();
}

const Value::List& Value::elements() const {
  if (!is_list() || holds_primitives()) wrong_kind("a list of non-primitive elements");
  return std::get<List>(data_);
}

const Value& Value::at(size_t index) const {
  const auto& list = elements();
  if (index >= list.size())
    throw PathError("index " + std::to_string(index) + " out of range (" + std::to_string(list.size()) + " items)");
  return list[index];
}

const PrimitiveArray& Value::primitives() const {
  if (auto* p = std::get_if<PrimitiveArray>(&data_)) return *p;
  wrong_kind("a list of primitives");
}

void Value::check_primitive_element(size_t size, bool is_float, const char* wanted) const {
  const auto& p = primitives();
  bool element_is_float = p.element == Primitive::float32 || p.element == Primitive::float64;
  if (size_of(p.element) != size || element_is_float != is_float) wrong_kind(wanted);
}

Value Value::element(size_t index) const {
  if (!holds_primitives()) return at(index);
  const auto& p = primitives();
  if (index >= p.count)
    throw PathError("index " + std::to_string(index) + " out of range (" + std::to_string(p.count) + " items)");
  const Type& t = *type_->element;
  switch (p.element) {
    case Primitive::boolean: return Value(t, p.at<uint8_t>(index) != 0);
    case Primitive::char8: return Value(t, int64_t{p.at<char>(index)});
    case Primitive::int8: return Value(t, int64_t{p.at<int8_t>(index)});
    case Primitive::uint8: return Value(t, uint64_t{p.at<uint8_t>(index)});
    case Primitive::int16: return Value(t, int64_t{p.at<int16_t>(index)});
    case Primitive::uint16: return Value(t, uint64_t{p.at<uint16_t>(index)});
    case Primitive::int32: return Value(t, int64_t{p.at<int32_t>(index)});
    case Primitive::uint32: return Value(t, uint64_t{p.at<uint32_t>(index)});
    case Primitive::int64: return Value(t, p.at<int64_t>(index));
    case Primitive::uint64: return Value(t, p.at<uint64_t>(index));
    case Primitive::float32: return Value(t, double{p.at<float>(index)});
    case Primitive::float64: return Value(t, p.at<double>(index));
  }
  return Value(t, false);
}

Value Value::select(std::string_view path) const {
  const Value* current = this;
  std::optional<Value> element_copy;  // an element of a primitive list has no Value of its own
  std::string walked;
  for (const auto& step : parse_path(path)) {
    if (!step.name.empty()) {
      if (!current->is_struct())
        throw PathError("cannot take member '" + step.name + "' of " + prefix_text(walked) + " (type " +
                        current->type().describe() + ")");
      current = &current->member(step.name);
      walked += (walked.empty() ? "" : ".") + step.name;
    } else {
      if (!current->is_list())
        throw PathError("cannot index " + prefix_text(walked) + " (type " + current->type().describe() + ")");
      if (current->holds_primitives()) {
        element_copy = current->element(step.index);
        current = &*element_copy;
      } else {
        current = &current->at(step.index);
      }
      walked += "[" + std::to_string(step.index) + "]";
    }
  }
  return *current;
}

const Type& resolve_path(const StructType& root, std::string_view path) {
  const Type* current = root.type;
  std::string walked;
  for (const auto& step : parse_path(path)) {
    if (!step.name.empty()) {
      if (current->kind != Type::Kind::structure)
        throw PathError("cannot take member '" + step.name + "' of " + prefix_text(walked) + " (type " +
                        current->describe() + ")");
      const Member* m = current->structure->find(step.name);
      if (!m)
        throw PathError("no member '" + step.name + "' in " + current->structure->name + " (members: " +
                        current->structure->member_names() + ")");
      current = m->type;
      walked += (walked.empty() ? "" : ".") + step.name;
    } else {
      if (!current->is_list())
        throw PathError("cannot index " + prefix_text(walked) + " (type " + current->describe() + ")");
      if (current->kind == Type::Kind::array && step.index >= current->length)
        throw PathError("index " + std::to_string(step.index) + " out of range for " + current->describe());
      current = current->element;
      walked += "[" + std::to_string(step.index) + "]";
    }
  }
  return *current;
}

}  // namespace humanav::cdr
