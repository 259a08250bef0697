#include <humanav/launch/report.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

namespace humanav::launch {
namespace {

// A small indenting JSON writer: enough for the report, no dependency for it.
class JsonWriter {
 public:
  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }

  JsonWriter& key(std::string_view name) {
    next_item();
    quoted(name);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  JsonWriter& value(std::string_view s) {
    next_item();
    quoted(s);
    return *this;
  }
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b) { return raw(b ? "true" : "false"); }
  JsonWriter& value(int i) { return raw(std::to_string(i)); }
  JsonWriter& value(double d) {
    if (!std::isfinite(d)) return raw("null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", d);
    return raw(buf);
  }

  std::string str() const { return out_ + "\n"; }

 private:
  JsonWriter& raw(std::string_view text) {
    next_item();
    out_ += text;
    return *this;
  }
  JsonWriter& open(char bracket) {
    next_item();
    out_ += bracket;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char bracket) {
    bool empty = first_.back();
    first_.pop_back();
    if (!empty) newline();
    out_ += bracket;
    return *this;
  }
  // Comma and indentation before an item, except for the value right after its key.
  void next_item() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    newline();
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  void quoted(std::string_view s) {
    out_ += '"';
    for (char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\t': out_ += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out_ += buf;
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
  }

  std::string out_;
  std::vector<bool> first_;   // per open bracket: no item written yet
  bool after_key_ = false;
};

void write_exit(JsonWriter& json, const ExitRecord& exit) {
  json.begin_object().key("at_s").value(exit.at_s).key("uptime_s").value(exit.uptime_s);
  json.key("status").value(exit.description);
  if (exit.code) json.key("code").value(*exit.code);
  if (exit.signal) json.key("signal").value(*exit.signal);
  json.key("killed_after_grace").value(exit.killed_after_grace).end_object();
}

void write_child(JsonWriter& json, const ChildReport& child) {
  json.begin_object();
  json.key("name").value(child.name).key("host").value(child.host).key("executable").value(child.executable);
  json.key("restart").value(child.restart_policy).key("state").value(child.state);
  json.key("starts").value(child.starts).key("restarts").value(child.restarts).key("uptime_s").value(child.uptime_s);
  json.key("start_times_s").begin_array();
  for (double t : child.start_times_s) json.value(t);
  json.end_array();
  json.key("exits").begin_array();
  for (auto& exit : child.exits) write_exit(json, exit);
  json.end_array();
  json.end_object();
}

}  // namespace

std::string report_json(const RunDescription& run, const RunResult& result, const std::vector<ChildReport>& children) {
  JsonWriter json;
  json.begin_object();
  json.key("manifest").value(run.manifest).key("name").value(run.name).key("host").value(run.host);
  json.key("domain").value(run.domain).key("dds_config").value(run.dds_config);
  json.key("started_at").value(run.started_at).key("elapsed_s").value(result.elapsed_s);
  json.key("ending").value(to_string(result.ending)).key("exit_code").value(result.exit_code());
  json.key("components").begin_array();
  for (auto& child : children) write_child(json, child);
  json.end_array();
  json.end_object();
  return json.str();
}

void write_report(const std::string& path, const RunDescription& run, const RunResult& result,
                  const std::vector<ChildReport>& children) {
  std::ofstream out(path);
  out << report_json(run, result, children);
  if (!out) throw std::runtime_error("cannot write the report " + path);
}

std::string utc_timestamp() {
  std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

}  // namespace humanav::launch
