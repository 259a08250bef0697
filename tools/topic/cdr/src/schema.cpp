#include <humanav/cdr/schema.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>

namespace humanav::cdr {

size_t size_of(Primitive p) {
  switch (p) {
    case Primitive::boolean:
    case Primitive::char8:
    case Primitive::int8:
    case Primitive::uint8: return 1;
    case Primitive::int16:
    case Primitive::uint16: return 2;
    case Primitive::int32:
    case Primitive::uint32:
    case Primitive::float32: return 4;
    case Primitive::int64:
    case Primitive::uint64:
    case Primitive::float64: return 8;
  }
  return 1;
}

std::string_view name_of(Primitive p) {
  switch (p) {
    case Primitive::boolean: return "boolean";
    case Primitive::char8: return "char";
    case Primitive::int8: return "int8";
    case Primitive::uint8: return "uint8";
    case Primitive::int16: return "int16";
    case Primitive::uint16: return "uint16";
    case Primitive::int32: return "int32";
    case Primitive::uint32: return "uint32";
    case Primitive::int64: return "int64";
    case Primitive::uint64: return "uint64";
    case Primitive::float32: return "float";
    case Primitive::float64: return "double";
  }
  return "?";
}

std::string Type::describe() const {
  switch (kind) {
    case Kind::primitive: return std::string(name_of(primitive));
    case Kind::string: return length ? "string<" + std::to_string(length) + ">" : "string";
    case Kind::sequence:
      return "sequence<" + element->describe() + (length ? ", " + std::to_string(length) : "") + ">";
    case Kind::array: {
      std::string dims;
      const Type* t = this;
      for (; t->kind == Kind::array; t = t->element) dims += "[" + std::to_string(t->length) + "]";
      return t->describe() + dims;
    }
    case Kind::structure: return structure->name;
    case Kind::enumeration: return enumeration->name;
  }
  return "?";
}

const Member* StructType::find(std::string_view member) const {
  auto it = std::find_if(members.begin(), members.end(), [&](const Member& m) { return m.name == member; });
  return it == members.end() ? nullptr : &*it;
}

std::string StructType::member_names() const {
  std::string out;
  for (const auto& m : members) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

const Enumerator* EnumType::find(uint32_t value) const {
  auto it = std::find_if(enumerators.begin(), enumerators.end(), [&](const Enumerator& e) { return e.value == value; });
  return it == enumerators.end() ? nullptr : &*it;
}

SchemaError::SchemaError(int line, const std::string& message)
    : std::runtime_error("IDL line " + std::to_string(line) + ": " + message), line_(line) {}

namespace {

struct Token {
  enum class Kind { identifier, number, string, punct, end };
  Kind kind;
  std::string text;
  int line;
};

// Splits IDL text into tokens; comments and preprocessor lines are dropped.
std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  int line = 1;
  bool line_start = true;
  size_t i = 0;
  auto at = [&](size_t k) { return k < text.size() ? text[k] : '\0'; };
  while (i < text.size()) {
    char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = true;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '#' && line_start) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '/' && at(i + 1) == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '/' && at(i + 1) == '*') {
      size_t end = text.find("*/", i + 2);
      if (end == std::string_view::npos) throw SchemaError(line, "unterminated /* comment");
      line += static_cast<int>(std::count(text.begin() + i, text.begin() + end, '\n'));
      i = end + 2;
    } else {
      line_start = false;
      size_t start = i;
      Token::Kind kind;
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        while (std::isalnum(static_cast<unsigned char>(at(i))) || at(i) == '_') ++i;
        kind = Token::Kind::identifier;
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        while (std::isalnum(static_cast<unsigned char>(at(i))) || at(i) == '.') ++i;
        kind = Token::Kind::number;
      } else if (c == '"') {
        ++i;
        while (i < text.size() && text[i] != '"' && text[i] != '\n') i += text[i] == '\\' ? 2 : 1;
        if (at(i) != '"') throw SchemaError(line, "unterminated string literal");
        ++i;
        kind = Token::Kind::string;
      } else {
        i += (c == ':' && at(i + 1) == ':') ? 2 : 1;
        kind = Token::Kind::punct;
      }
      tokens.push_back({kind, std::string(text.substr(start, i - start)), line});
    }
  }
  tokens.push_back({Token::Kind::end, "end of text", line});
  return tokens;
}

struct Annotations {
  bool key = false;
  std::optional<uint32_t> value;
};

}  // namespace

// Recursive descent over the tokens; types are created in the schema as they are defined, so a
// name resolves to what was declared before it (as IDL requires).
class Parser {
 public:
  Parser(Schema& schema, std::vector<Token> tokens) : schema_(schema), tokens_(std::move(tokens)) {}

  void parse_specification() {
    parse_definitions();
    if (peek().kind != Token::Kind::end) fail("unexpected '" + peek().text + "'");
  }

 private:
  // --- token access ---
  const Token& peek(size_t ahead = 0) const { return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)]; }
  bool peek_is(std::string_view text) const { return peek().kind != Token::Kind::string && peek().text == text; }
  const Token& next() {
    const Token& t = peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  bool accept(std::string_view text) {
    if (!peek_is(text)) return false;
    next();
    return true;
  }
  void expect(std::string_view text) {
    if (!accept(text)) fail("expected '" + std::string(text) + "', found '" + peek().text + "'");
  }
  std::string expect_identifier(std::string_view what) {
    if (peek().kind != Token::Kind::identifier) fail("expected " + std::string(what) + ", found '" + peek().text + "'");
    return next().text;
  }
  uint32_t expect_number(std::string_view what) {
    const Token& t = peek();
    uint32_t value = 0;
    bool hex = t.text.size() > 2 && t.text[0] == '0' && (t.text[1] == 'x' || t.text[1] == 'X');
    const char* first = t.text.data() + (hex ? 2 : 0);
    const char* last = t.text.data() + t.text.size();
    auto [end, ec] = std::from_chars(first, last, value, hex ? 16 : 10);
    if (t.kind != Token::Kind::number || ec != std::errc() || end != last)
      fail("expected " + std::string(what) + " (an unsigned integer literal), found '" + t.text + "'");
    next();
    return value;
  }
  [[noreturn]] void fail(const std::string& message) const { throw SchemaError(peek().line, message); }

  // --- definitions ---
  void parse_definitions() {
    while (peek().kind != Token::Kind::end && !peek_is("}")) {
      Annotations annotations = parse_annotations();
      (void)annotations;  // type-level annotations (@final, @appendable, ...) do not change XCDR1 final layout
      if (accept("module")) parse_module();
      else if (accept("struct")) parse_struct();
      else if (accept("enum")) parse_enum();
      else if (accept("typedef")) parse_typedef();
      else if (accept(";")) continue;
      else if (peek().kind == Token::Kind::identifier && is_unsupported_construct(peek().text))
        fail("'" + peek().text + "' is not supported by this decoder");
      else fail("expected module, struct, enum or typedef, found '" + peek().text + "'");
    }
  }

  static bool is_unsupported_construct(std::string_view word) {
    static const char* const words[] = {"union", "const", "interface", "bitset", "bitmask", "exception",
                                        "valuetype", "native", "abstract", "local"};
    return std::any_of(std::begin(words), std::end(words), [&](const char* w) { return word == w; });
  }

  Annotations parse_annotations() {
    Annotations a;
    while (accept("@")) {
      std::string name = expect_identifier("an annotation name");
      while (accept("::")) name = expect_identifier("an annotation name");
      std::vector<Token> args;
      if (accept("(")) {
        for (int depth = 1; depth > 0;) {
          if (peek().kind == Token::Kind::end) fail("unterminated annotation @" + name);
          if (peek_is("(")) ++depth;
          if (peek_is(")")) --depth;
          if (depth > 0) args.push_back(peek());
          next();
        }
      }
      if (name == "key") a.key = args.empty() || args[0].text != "FALSE";
      if (name == "value") a.value = annotation_number(name, args);
    }
    return a;
  }

  uint32_t annotation_number(const std::string& name, const std::vector<Token>& args) const {
    uint32_t value = 0;
    if (args.size() != 1 ||
        std::from_chars(args[0].text.data(), args[0].text.data() + args[0].text.size(), value).ec != std::errc())
      fail("@" + name + " expects one unsigned integer");
    return value;
  }

  void parse_module() {
    scope_.push_back(expect_identifier("a module name"));
    expect("{");
    parse_definitions();
    expect("}");
    expect(";");
    scope_.pop_back();
  }

  void parse_struct() {
    std::string name = expect_identifier("a struct name");
    if (accept(";")) return;  // forward declaration
    if (peek_is(":")) fail("struct inheritance is not supported (struct " + name + ")");
    StructType& st = schema_.structs_.emplace_back();
    st.name = scoped(name);
    Type& type = new_type(Type::Kind::structure);
    type.structure = &st;
    st.type = &type;
    declare(st.name, &type);  // before the members, so a struct may hold a sequence of itself
    expect("{");
    while (!accept("}")) parse_member(st);
    expect(";");
  }

  void parse_member(StructType& st) {
    Annotations annotations = parse_annotations();
    const Type* base = parse_type_spec();
    do {
      Member m;
      m.name = expect_identifier("a member name");
      m.type = parse_array_dimensions(base);
      m.key = annotations.key;
      if (st.find(m.name)) fail("member '" + m.name + "' declared twice in " + st.name);
      st.members.push_back(std::move(m));
    } while (accept(","));
    expect(";");
  }

  void parse_enum() {
    EnumType& en = schema_.enums_.emplace_back();
    en.name = scoped(expect_identifier("an enum name"));
    Type& type = new_type(Type::Kind::enumeration);
    type.enumeration = &en;
    expect("{");
    uint32_t next_value = 0;
    do {
      if (peek_is("}")) break;  // trailing comma
      Annotations annotations = parse_annotations();
      Enumerator e;
      e.name = expect_identifier("an enumerator");
      e.value = annotations.value.value_or(next_value);
      next_value = e.value + 1;
      en.enumerators.push_back(std::move(e));
    } while (accept(","));
    expect("}");
    expect(";");
    if (en.enumerators.empty()) fail("enum " + en.name + " has no enumerators");
    declare(en.name, &type);
  }

  void parse_typedef() {
    const Type* base = parse_type_spec();
    do {
      std::string name = expect_identifier("a typedef name");
      declare(scoped(name), parse_array_dimensions(base));
    } while (accept(","));
    expect(";");
  }

  // --- types ---
  const Type* parse_array_dimensions(const Type* element) {
    std::vector<uint32_t> dims;
    while (accept("[")) {
      dims.push_back(expect_number("an array length"));
      if (dims.back() == 0) fail("array length must be positive");
      expect("]");
    }
    // double m[3][4] is three arrays of four: wrap from the innermost dimension outwards.
    for (auto it = dims.rbegin(); it != dims.rend(); ++it) {
      Type& array = new_type(Type::Kind::array);
      array.element = element;
      array.length = *it;
      element = &array;
    }
    return element;
  }

  const Type* parse_type_spec() {
    if (accept("sequence")) {
      expect("<");
      Type& seq = new_type(Type::Kind::sequence);
      seq.element = parse_type_spec();
      if (accept(",")) seq.length = expect_number("a sequence bound");
      expect(">");
      return &seq;
    }
    if (accept("string")) {
      Type& str = new_type(Type::Kind::string);
      if (accept("<")) {
        str.length = expect_number("a string bound");
        expect(">");
      }
      return &str;
    }
    if (auto p = parse_primitive()) return primitive(*p);
    return resolve(parse_scoped_name());
  }

  std::optional<Primitive> parse_primitive() {
    static const std::pair<const char*, Primitive> simple[] = {
        {"boolean", Primitive::boolean}, {"char", Primitive::char8},    {"octet", Primitive::uint8},
        {"int8", Primitive::int8},       {"uint8", Primitive::uint8},   {"int16", Primitive::int16},
        {"uint16", Primitive::uint16},   {"int32", Primitive::int32},   {"uint32", Primitive::uint32},
        {"int64", Primitive::int64},     {"uint64", Primitive::uint64}, {"float", Primitive::float32},
        {"double", Primitive::float64},  {"short", Primitive::int16}};
    for (auto& [word, p] : simple)
      if (accept(word)) return p;
    for (const char* word : {"wchar", "wstring", "any", "fixed", "map", "Object"})
      if (peek_is(word)) fail("type '" + std::string(word) + "' is not supported by this decoder");
    if (accept("unsigned")) {
      if (accept("short")) return Primitive::uint16;
      expect("long");
      return accept("long") ? Primitive::uint64 : Primitive::uint32;
    }
    if (accept("long")) {
      if (peek_is("double")) fail("long double is not supported by this decoder");
      return accept("long") ? Primitive::int64 : Primitive::int32;
    }
    return std::nullopt;
  }

  struct ScopedName {
    std::string text;  // parts joined with "::"
    bool absolute = false;
  };

  ScopedName parse_scoped_name() {
    ScopedName name;
    name.absolute = accept("::");
    name.text = expect_identifier("a type");
    while (accept("::")) name.text += "::" + expect_identifier("a name after '::'");
    return name;
  }

  // A relative name is looked up from the innermost enclosing module outwards.
  const Type* resolve(const ScopedName& name) {
    size_t innermost = name.absolute ? 0 : scope_.size();
    for (size_t depth = innermost + 1; depth-- > 0;) {
      auto it = schema_.named_.find(module_prefix(depth) + name.text);
      if (it != schema_.named_.end()) return it->second;
    }
    std::string module = module_prefix(innermost);
    std::string where = module.empty() ? "" : " (looked up from module " + module.substr(0, module.size() - 2) + ")";
    fail("unknown type '" + std::string(name.absolute ? "::" : "") + name.text + "'" + where);
  }

  // "humanav::msg::" for depth 2 inside module msg of module humanav.
  std::string module_prefix(size_t depth) const {
    std::string prefix;
    for (size_t i = 0; i < depth; ++i) prefix += scope_[i] + "::";
    return prefix;
  }

  const Type* primitive(Primitive p) {
    auto& cached = primitives_[static_cast<size_t>(p)];
    if (!cached) {
      Type& t = new_type(Type::Kind::primitive);
      t.primitive = p;
      cached = &t;
    }
    return cached;
  }

  Type& new_type(Type::Kind kind) {
    Type& t = schema_.types_.emplace_back();
    t.kind = kind;
    return t;
  }

  std::string scoped(const std::string& name) const { return module_prefix(scope_.size()) + name; }

  void declare(const std::string& scoped_name, const Type* type) {
    if (!schema_.named_.emplace(scoped_name, type).second) fail("'" + scoped_name + "' is defined twice");
  }

  Schema& schema_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  std::vector<std::string> scope_;
  const Type* primitives_[12] = {};
};

Schema Schema::parse(std::string_view idl) {
  Schema schema;
  Parser(schema, tokenize(idl)).parse_specification();
  return schema;
}

const StructType* Schema::find_struct(std::string_view scoped_name) const {
  if (scoped_name.substr(0, 2) == "::") scoped_name.remove_prefix(2);
  auto it = named_.find(scoped_name);
  if (it == named_.end() || it->second->kind != Type::Kind::structure) return nullptr;
  return it->second->structure;
}

const StructType& Schema::get_struct(std::string_view scoped_name) const {
  if (const StructType* st = find_struct(scoped_name)) return *st;
  std::string known;
  for (auto& n : struct_names()) known += (known.empty() ? "" : ", ") + n;
  throw SchemaError(0, "no struct '" + std::string(scoped_name) + "' in the schema (structs: " + known + ")");
}

std::vector<std::string> Schema::struct_names() const {
  std::vector<std::string> names;
  for (const auto& s : structs_) names.push_back(s.name);
  return names;
}

}  // namespace humanav::cdr
