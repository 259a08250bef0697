#include <humanav/cdr/printer.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace humanav::cdr {
namespace {

template <class F>
std::string format_float(F v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  std::string text(buf, ec == std::errc() ? end : buf);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";  // keep floats recognisable as floats
  return text;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\x%02x", c);
          out += esc;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string format_char(int64_t c) {
  if (c >= 0x20 && c < 0x7f && c != '\'') return "'" + std::string(1, static_cast<char>(c)) + "'";
  return std::to_string(c);
}

// Values printed inline in a flow list: everything but structs and lists.
bool is_scalar(const Type& t) { return t.kind != Type::Kind::structure && !t.is_list(); }

class YamlPrinter {
 public:
  YamlPrinter(std::ostream& out, const PrintOptions& options) : out_(out), options_(options) {}

  void print(const Value& v) {
    if (v.is_struct()) print_members(v, 0);
    else if (v.is_list()) print_list_value(v, 0, /*after_key=*/false);
    else out_ << format_scalar(v) << "\n";
  }

 private:
  void print_members(const Value& s, size_t indent) {
    const auto& decl = s.type().structure->members;
    const auto& values = s.members();
    if (values.empty()) out_ << pad(indent) << "{}\n";
    for (size_t i = 0; i < values.size(); ++i) print_member(decl[i].name, values[i], indent);
  }

  void print_member(const std::string& name, const Value& v, size_t indent) {
    out_ << pad(indent) << name << ":";
    if (v.is_struct()) {
      out_ << "\n";
      print_members(v, indent + 2);
    } else if (v.is_list()) {
      print_list_value(v, indent + 2, /*after_key=*/true);
    } else {
      out_ << " " << format_scalar(v) << "\n";
    }
  }

  // A list either inline ("[1, 2, ...]") or, for lists of structs and lists, as a block.
  void print_list_value(const Value& list, size_t indent, bool after_key) {
    const char* lead = after_key ? " " : "";
    if (!options_.arrays) {
      out_ << lead << summary(list) << "\n";
    } else if (is_scalar(*list.type().element) || list.size() == 0) {
      out_ << lead << flow(list) << "\n";
    } else {
      if (after_key) out_ << "\n";
      print_block_list(list, indent);
    }
  }

  void print_block_list(const Value& list, size_t indent) {
    size_t shown = shown_count(list.size());
    for (size_t i = 0; i < shown; ++i) {
      const Value& e = list.at(i);
      if (e.is_struct()) {
        // "- first: 1" then the other members aligned under "first".
        std::ostringstream block;
        YamlPrinter(block, options_).print_members(e, indent + 2);
        std::string text = block.str();
        out_ << pad(indent) << "- " << text.substr(indent + 2);
      } else {
        out_ << pad(indent) << "-";
        print_list_value(e, indent + 2, /*after_key=*/true);
      }
    }
    if (shown < list.size()) out_ << pad(indent) << "... (" << list.size() << " items)\n";
  }

  std::string flow(const Value& list) const {
    size_t shown = shown_count(list.size());
    std::string text = "[";
    for (size_t i = 0; i < shown; ++i) text += (i ? ", " : "") + format_scalar(list.element(i));
    if (shown < list.size()) text += ", ... (" + std::to_string(list.size()) + " items)";
    return text + "]";
  }

  static std::string summary(const Value& list) {
    if (list.type().kind == Type::Kind::array) return "<" + list.type().describe() + ">";
    return "<" + list.type().describe() + ", length " + std::to_string(list.size()) + ">";
  }

  size_t shown_count(size_t n) const { return options_.max_items == 0 ? n : std::min(n, options_.max_items); }
  static std::string pad(size_t n) { return std::string(n, ' '); }

  std::ostream& out_;
  const PrintOptions& options_;
};

}  // namespace

std::string format_scalar(const Value& v) {
  const Type& t = v.type();
  switch (t.kind) {
    case Type::Kind::string: return quote(v.as_string());
    case Type::Kind::enumeration: {
      auto name = v.enumerator();
      return name.empty() ? std::to_string(v.as_uint()) : std::string(name);
    }
    case Type::Kind::primitive:
      switch (t.primitive) {
        case Primitive::boolean: return v.as_bool() ? "true" : "false";
        case Primitive::char8: return format_char(v.as_int());
        case Primitive::float32: return format_float(static_cast<float>(v.as_double()));
        case Primitive::float64: return format_float(v.as_double());
        case Primitive::int8:
        case Primitive::int16:
        case Primitive::int32:
        case Primitive::int64: return std::to_string(v.as_int());
        default: return std::to_string(v.as_uint());
      }
    default: throw PathError("value of type " + t.describe() + " is not a scalar");
  }
}

void print_yaml(std::ostream& out, const Value& value, const PrintOptions& options) {
  YamlPrinter(out, options).print(value);
}

std::string to_yaml(const Value& value, const PrintOptions& options) {
  std::ostringstream out;
  print_yaml(out, value, options);
  return out.str();
}

}  // namespace humanav::cdr
