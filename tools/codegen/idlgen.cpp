// Build-time generator: reads idl/topics.yaml and the IDL files and writes
//   humanav/msg/types.hpp/.cpp   TypeSupport<T> for every struct (descriptor, scoped name,
//                                self-contained IDL schema text for MCAP / Foxglove)
//   humanav/topics.hpp/.cpp      one TopicSpec<T> constant per topic plus a runtime table.
// It understands the subset of IDL the project writes (modules, structs, enums, #include).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct IdlFile {
  std::string name;                   // file name, e.g. sensors.idl
  std::string text;                   // full text
  std::vector<std::string> includes;  // included file names
  std::vector<std::string> structs;   // scoped names, e.g. humanav::msg::Image
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_if_changed(const fs::path& path, const std::string& content) {
  if (fs::exists(path) && read_file(path) == content) return;
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string strip_comments(const std::string& text) {
  static const std::regex comments(R"(//[^\n]*|/\*[\s\S]*?\*/)");
  return std::regex_replace(text, comments, " ");
}

std::string strip_preprocessor(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '#') continue;
    out += line + "\n";
  }
  return out;
}

// Walks the tokens keeping a scope stack; records struct names at module scope.
std::vector<std::string> find_structs(const std::string& text) {
  static const std::regex token(R"([A-Za-z_][A-Za-z0-9_]*|\{|\}|;|"[^"]*"|\S)");
  std::vector<std::string> tokens;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), token); it != std::sregex_iterator(); ++it)
    tokens.push_back(it->str());
  std::vector<std::pair<std::string, bool>> scopes;  // name, is_module
  std::vector<std::string> structs;
  for (size_t i = 0; i < tokens.size(); ++i) {
    const auto& t = tokens[i];
    bool opens_named = (t == "module" || t == "struct" || t == "enum" || t == "union") && i + 2 < tokens.size();
    if (opens_named && tokens[i + 2] == "{") {
      bool at_module_scope = std::all_of(scopes.begin(), scopes.end(), [](auto& s) { return s.second; });
      std::string scoped;
      for (auto& s : scopes) scoped += s.first + "::";
      if (t == "struct" && at_module_scope) structs.push_back(scoped + tokens[i + 1]);
      scopes.emplace_back(tokens[i + 1], t == "module");
      i += 2;
    } else if (t == "{") {
      scopes.emplace_back("", false);
    } else if (t == "}") {
      if (scopes.empty()) throw std::runtime_error("unbalanced '}'");
      scopes.pop_back();
    }
  }
  if (!scopes.empty()) throw std::runtime_error("unbalanced '{'");
  return structs;
}

IdlFile parse_idl(const fs::path& path) {
  IdlFile f;
  f.name = path.filename().string();
  f.text = read_file(path);
  static const std::regex include(R"(#\s*include\s*[<"]([^>"]+)[>"])");
  for (auto it = std::sregex_iterator(f.text.begin(), f.text.end(), include); it != std::sregex_iterator(); ++it)
    f.includes.push_back(fs::path((*it)[1].str()).filename().string());
  f.structs = find_structs(strip_comments(strip_preprocessor(f.text)));
  return f;
}

// Dependencies first, each file once: the self-contained schema of a type in `name`.
void collect_in_order(const std::map<std::string, IdlFile>& files, const std::string& name,
                      std::set<std::string>& seen, std::vector<std::string>& order) {
  if (seen.count(name)) return;
  seen.insert(name);
  auto it = files.find(name);
  if (it == files.end()) throw std::runtime_error("included IDL file not found: " + name);
  for (auto& inc : it->second.includes) collect_in_order(files, inc, seen, order);
  order.push_back(name);
}

std::string c_name(const std::string& scoped) { return std::regex_replace(scoped, std::regex("::"), "_"); }

std::string identifier(const std::string& topic) {
  std::string id;
  for (char c : topic) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return id;
}

struct Topic {
  std::string name, type, qos, producer;
};

std::vector<Topic> read_topics(const fs::path& path, const std::set<std::string>& known_types) {
  YAML::Node root = YAML::LoadFile(path.string());
  std::vector<Topic> topics;
  std::set<std::string> names;
  static const std::set<std::string> profiles{"sensor", "command", "latched"};
  for (const auto& node : root["topics"]) {
    Topic t{node["name"].as<std::string>(), node["type"].as<std::string>(), node["qos"].as<std::string>(),
            node["producer"] ? node["producer"].as<std::string>() : ""};
    auto where = path.string() + ":" + std::to_string(node.Mark().line + 1) + ": ";
    if (!known_types.count(t.type)) throw std::runtime_error(where + "unknown type " + t.type);
    if (!profiles.count(t.qos)) throw std::runtime_error(where + "unknown qos profile " + t.qos);
    if (!names.insert(t.name).second) throw std::runtime_error(where + "duplicate topic " + t.name);
    if (!std::regex_match(t.name, std::regex("[a-z0-9_]+(/[a-z0-9_]+)*")))
      throw std::runtime_error(where + "topic name must be lower-case words separated by '/': " + t.name);
    topics.push_back(t);
  }
  return topics;
}

std::string raw_literal(const std::string& text) { return "R\"humanav_idl(" + text + ")humanav_idl\""; }

void generate_types(const std::map<std::string, IdlFile>& files, const fs::path& out) {
  std::ostringstream hpp, cpp;
  hpp << "// Generated by tools/codegen/idlgen from idl/*.idl. Do not edit.\n#pragma once\n\n"
      << "#include <humanav/msg/type_support.hpp>\n\n";
  for (auto& [name, f] : files) hpp << "#include <humanav/msg/" << fs::path(name).stem().string() << ".h>\n";
  hpp << "\nnamespace humanav::msg {\n\n";
  cpp << "// Generated by tools/codegen/idlgen from idl/*.idl. Do not edit.\n#include <humanav/msg/types.hpp>\n\n"
      << "#include <algorithm>\n#include <array>\n\nnamespace humanav::msg {\nnamespace {\n\n";
  std::vector<std::string> registry;
  for (auto& [name, f] : files) {
    std::set<std::string> seen;
    std::vector<std::string> order;
    collect_in_order(files, name, seen, order);
    std::string schema;
    for (auto& dep : order) schema += strip_preprocessor(files.at(dep).text);
    auto schema_var = "kSchema_" + identifier(fs::path(name).stem().string());
    cpp << "constexpr const char* " << schema_var << " = " << raw_literal(schema) << ";\n\n";
    for (auto& s : f.structs) {
      auto c = c_name(s);
      hpp << "template <>\nstruct TypeSupport<" << c << "> {\n"
          << "  static constexpr std::string_view name{\"" << s << "\"};\n"
          << "  static const dds_topic_descriptor_t* descriptor() { return &" << c << "_desc; }\n"
          << "  static std::string_view schema();\n};\n\n";
      cpp << "}  // namespace\nstd::string_view TypeSupport<" << c << ">::schema() { return " << schema_var
          << "; }\nnamespace {\n\n";
      registry.push_back("  TypeInfo{\"" + s + "\", &" + c + "_desc, " + schema_var + "},");
    }
  }
  hpp << "}  // namespace humanav::msg\n";
  cpp << "const std::array<TypeInfo, " << registry.size() << "> kTypes{{\n";
  for (auto& r : registry) cpp << r << "\n";
  cpp << "}};\n\n}  // namespace\n\n"
      << "std::span<const TypeInfo> all_types() { return kTypes; }\n\n"
      << "const TypeInfo* find_type(std::string_view name) {\n"
      << "  auto it = std::find_if(kTypes.begin(), kTypes.end(), [&](const TypeInfo& t) { return t.name == name; });\n"
      << "  return it == kTypes.end() ? nullptr : &*it;\n}\n\n}  // namespace humanav::msg\n";
  write_if_changed(out / "humanav/msg/types.hpp", hpp.str());
  write_if_changed(out / "humanav/msg/types.cpp", cpp.str());
}

void generate_topics(const std::vector<Topic>& topics, const fs::path& out) {
  std::ostringstream hpp, cpp;
  hpp << "// Generated by tools/codegen/idlgen from idl/topics.yaml. Do not edit.\n#pragma once\n\n"
      << "#include <humanav/msg/types.hpp>\n\n#include <span>\n#include <string_view>\n\n"
      << "namespace humanav::topics {\n\n";
  cpp << "// Generated by tools/codegen/idlgen from idl/topics.yaml. Do not edit.\n#include <humanav/topics.hpp>\n\n"
      << "#include <algorithm>\n#include <array>\n\nnamespace humanav::topics {\nnamespace {\n\n"
      << "const std::array<msg::TopicInfo, " << topics.size() << "> kTopics{{\n";
  for (auto& t : topics) {
    auto qos = "msg::QosProfile::" + t.qos;
    hpp << "// " << t.type << ", " << t.qos << ", from " << t.producer << "\n"
        << "inline constexpr msg::TopicSpec<" << c_name(t.type) << "> " << identifier(t.name) << "{\"" << t.name
        << "\", " << qos << "};\n";
    cpp << "  msg::TopicInfo{\"" << t.name << "\", \"" << t.type << "\", " << qos << ", \"" << t.producer
        << "\", msg::find_type(\"" << t.type << "\")},\n";
  }
  hpp << "\n/// Every topic of idl/topics.yaml, in file order.\nstd::span<const msg::TopicInfo> all();\n"
      << "/// The topic of that name, or nullptr.\nconst msg::TopicInfo* find(std::string_view name);\n\n"
      << "}  // namespace humanav::topics\n";
  cpp << "}};\n\n}  // namespace\n\nstd::span<const msg::TopicInfo> all() { return kTopics; }\n\n"
      << "const msg::TopicInfo* find(std::string_view name) {\n"
      << "  auto it = std::find_if(kTopics.begin(), kTopics.end(), [&](const msg::TopicInfo& t) { return t.name == name; });\n"
      << "  return it == kTopics.end() ? nullptr : &*it;\n}\n\n}  // namespace humanav::topics\n";
  write_if_changed(out / "humanav/topics.hpp", hpp.str());
  write_if_changed(out / "humanav/topics.cpp", cpp.str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: idlgen <out-dir> <topics.yaml> <file.idl>...\n";
    return 2;
  }
  try {
    fs::path out = argv[1];
    std::map<std::string, IdlFile> files;
    std::set<std::string> types;
    for (int i = 3; i < argc; ++i) {
      auto f = parse_idl(argv[i]);
      for (auto& s : f.structs)
        if (!types.insert(s).second) throw std::runtime_error("struct defined twice: " + s);
      files[f.name] = f;
    }
    generate_types(files, out);
    generate_topics(read_topics(argv[2], types), out);
  } catch (const std::exception& e) {
    std::cerr << "idlgen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
