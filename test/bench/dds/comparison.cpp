#include "comparison.hpp"

#include "measurements.hpp"
#include "payloads.hpp"

#include <humanav/process/subprocess.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace humanav::bench {
namespace {

using namespace std::chrono_literals;

constexpr double kLatencyTarget = 1.5;     // ours / ddsperf, at most
constexpr double kThroughputTarget = 0.8;  // ours / ddsperf, at least
// ddsperf's "size" counts its fixed part (seq + key + sequence length, 12 bytes): this size
// makes its octet sequence exactly as long as our image data and point coordinates.
const std::string kDdsperfSize = std::to_string(kPayloadBytes + 12);

struct Command {
  std::vector<std::string> argv;
  std::string ready_marker;  // a line containing this means the process has its endpoints
};

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string join(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Starts `server`, waits until it is ready, runs `client` to its end, stops the server. Returns
// the output lines of the one that measures.
class PairRunner {
 public:
  PairRunner(std::string config, double seconds) : config_(std::move(config)), seconds_(seconds) {}

  std::vector<std::string> run(const Command& server_cmd, const Command& client_cmd, bool server_measures) {
    process::Subprocess server(spawn_options(server_cmd));
    wait_until_ready(server, server_cmd);
    process::Subprocess client(spawn_options(client_cmd));
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds_ + 30);
    std::optional<process::ExitStatus> client_status;
    while (!(client_status = client.wait(50ms))) {
      server.poll_output(0ms);  // keep its pipe drained
      if (std::chrono::steady_clock::now() > deadline) {
        client.stop();
        throw std::runtime_error("timed out: " + join(client_cmd.argv));
      }
    }
    auto server_status = server.stop(3000ms);
    if (!client_status->success())
      throw std::runtime_error(join(client_cmd.argv) + " " + client_status->describe() + "\n" + text(client));
    (void)server_status;  // stopped by us: SIGTERM is expected
    return server_measures ? server.lines() : client.lines();
  }

 private:
  process::SpawnOptions spawn_options(const Command& cmd) const {
    process::SpawnOptions o;
    o.argv = cmd.argv;
    o.env["CYCLONEDDS_URI"] = "file://" + config_;
    return o;
  }

  static void wait_until_ready(process::Subprocess& p, const Command& cmd) {
    auto deadline = std::chrono::steady_clock::now() + 15s;
    for (;;) {
      for (const auto& line : p.lines())
        if (line.find(cmd.ready_marker) != std::string::npos) return;
      if (!p.running() || std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("not ready: " + join(cmd.argv) + "\n" + text(p));
      p.poll_output(20ms);
    }
  }

  static std::string text(const process::Subprocess& p) {
    std::string s;
    for (const auto& l : p.lines()) s += l + "\n";
    return s;
  }

  std::string config_;
  double seconds_;
};

// The lines `parse_line` understands, parsed; the others (ddsperf's resource usage, ...) skipped.
template <class Parsed>
std::vector<Parsed> parse(const std::vector<std::string>& lines, std::optional<Parsed> (*parse_line)(const std::string&)) {
  std::vector<Parsed> out;
  for (const auto& l : lines)
    if (auto v = parse_line(l)) out.push_back(*v);
  return out;
}

// One payload's measurements of one round.
struct RoundResult {
  std::optional<LatencySummary> ours_latency, ddsperf_latency, ddsperf_waitset_latency;
  std::optional<double> ours_throughput, ddsperf_throughput;  // samples/s
};

class Comparison {
 public:
  explicit Comparison(const ComparisonOptions& o) : o_(o), runner_(o.config, o.seconds) {}

  Command ours(const std::string& role, const std::string& payload, double seconds) const {
    Command c{{o_.self, role, "--payload", payload, "--domain", std::to_string(o_.domain), "--seconds", fmt(seconds, 1)},
              "ready"};
    if (o_.batch) c.argv.push_back("--batch");
    if (o_.listener) c.argv.push_back("--listener");
    return c;
  }
  Command ddsperf(std::vector<std::string> mode, bool timed) const {
    Command c{{o_.ddsperf, "-i", std::to_string(o_.domain)}, "(self)"};
    if (timed) c.argv.insert(c.argv.end(), {"-D", fmt(o_.seconds, 1)});
    c.argv.insert(c.argv.end(), mode.begin(), mode.end());
    return c;
  }

  std::optional<LatencySummary> ours_latency(const std::string& payload) {
    auto lines = runner_.run(ours("pong", payload, o_.seconds + 60), ours("ping", payload, o_.seconds), false);
    return summarize_latency(parse(lines, parse_latency_line));
  }
  // dispatch "listener" (ddsperf's default) handles pings and pongs on Cyclone's receive thread;
  // "waitset" wakes an application thread for each sample, as our WaitLoop does.
  std::optional<LatencySummary> ddsperf_latency(const std::string& dispatch) {
    auto lines = runner_.run(ddsperf({"pong", dispatch}, false),
                             ddsperf({"ping", "size", kDdsperfSize, dispatch}, true), false);
    return summarize_latency(parse(lines, parse_ddsperf_ping_line));
  }
  std::optional<double> ours_throughput(const std::string& payload) {
    auto lines = runner_.run(ours("sub", payload, o_.seconds + 60), ours("pub", payload, o_.seconds), true);
    return summarize_throughput(parse(lines, parse_received_line));
  }
  std::optional<double> ddsperf_throughput() {
    auto lines = runner_.run(ddsperf({"sub"}, false), ddsperf({"pub", "size", kDdsperfSize}, true), true);
    return summarize_throughput(parse(lines, parse_ddsperf_sub_line));
  }

  // The order of the measurements rotates from round to round, so a drift of the machine's load
  // over the run does not always favour the same side.
  RoundResult round(const std::string& payload, int index) {
    RoundResult r;
    run_rotated(index, {[&] { r.ours_latency = ours_latency(payload); },
                        [&] { r.ddsperf_latency = ddsperf_latency("listener"); },
                        [&] { r.ddsperf_waitset_latency = ddsperf_latency("waitset"); }});
    run_rotated(index, {[&] { r.ours_throughput = ours_throughput(payload); },
                        [&] { r.ddsperf_throughput = ddsperf_throughput(); }});
    report_round(payload, index, r);
    return r;
  }

 private:
  static void run_rotated(int index, const std::vector<std::function<void()>>& measurements) {
    for (size_t i = 0; i < measurements.size(); ++i) measurements[(i + static_cast<size_t>(index)) % measurements.size()]();
  }

  static void report_round(const std::string& payload, int index, const RoundResult& r) {
    auto lat = [](const std::optional<LatencySummary>& l) { return l ? fmt(l->median_us, 1) + " us" : "n/a"; };
    auto thr = [](const std::optional<double>& t) { return t ? fmt(*t, 0) + "/s" : "n/a"; };
    std::cerr << "[bench dds] round " << index + 1 << " " << payload << ": latency ours " << lat(r.ours_latency)
              << ", ddsperf " << lat(r.ddsperf_latency) << " (waitset " << lat(r.ddsperf_waitset_latency)
              << "); throughput ours " << thr(r.ours_throughput)
              << ", ddsperf " << thr(r.ddsperf_throughput) << "\n";
  }

  const ComparisonOptions& o_;
  PairRunner runner_;
};

// Medians over the rounds of one payload.
struct PayloadResult {
  std::string payload;
  double latency_median_us, latency_p99_us, ddsperf_latency_median_us, ddsperf_latency_p99_us;
  double ddsperf_waitset_latency_median_us;
  double throughput, ddsperf_throughput;  // samples/s
  std::vector<double> latency_rounds, ddsperf_latency_rounds, ddsperf_waitset_latency_rounds, throughput_rounds,
      ddsperf_throughput_rounds;
  double latency_ratio() const { return latency_median_us / ddsperf_latency_median_us; }
  double throughput_ratio() const { return throughput / ddsperf_throughput; }
};

PayloadResult combine(const std::string& payload, const std::vector<RoundResult>& rounds) {
  PayloadResult p{};
  p.payload = payload;
  std::vector<double> p99, ddsperf_p99;
  for (const auto& r : rounds) {
    if (r.ours_latency) {
      p.latency_rounds.push_back(r.ours_latency->median_us);
      p99.push_back(r.ours_latency->p99_us);
    }
    if (r.ddsperf_latency) {
      p.ddsperf_latency_rounds.push_back(r.ddsperf_latency->median_us);
      ddsperf_p99.push_back(r.ddsperf_latency->p99_us);
    }
    if (r.ddsperf_waitset_latency) p.ddsperf_waitset_latency_rounds.push_back(r.ddsperf_waitset_latency->median_us);
    if (r.ours_throughput) p.throughput_rounds.push_back(*r.ours_throughput);
    if (r.ddsperf_throughput) p.ddsperf_throughput_rounds.push_back(*r.ddsperf_throughput);
  }
  p.latency_median_us = median(p.latency_rounds);
  p.latency_p99_us = median(p99);
  p.ddsperf_latency_median_us = median(p.ddsperf_latency_rounds);
  p.ddsperf_latency_p99_us = median(ddsperf_p99);
  p.ddsperf_waitset_latency_median_us = median(p.ddsperf_waitset_latency_rounds);
  p.throughput = median(p.throughput_rounds);
  p.ddsperf_throughput = median(p.ddsperf_throughput_rounds);
  return p;
}

double mb_per_s(double samples_per_s) { return samples_per_s * static_cast<double>(kPayloadBytes) / 1e6; }

void print_table(std::ostream& out, const ComparisonOptions& o, const std::vector<PayloadResult>& results) {
  out << "\nDDS: " << kPayloadBytes << "-byte payloads between two processes over loopback UDP\n"
      << "config " << o.config << ", domain " << o.domain << ", " << o.rounds << " rounds x " << fmt(o.seconds, 1)
      << " s per measurement, ours and ddsperf interleaved, medians over rounds\n";
  if (o.batch || o.listener)
    out << "investigation settings of ours:" << (o.batch ? " --batch" : "") << (o.listener ? " --listener" : "") << "\n";
  out << "\n";
  char line[256];
  auto row = [&](const std::string& what, const std::string& ours, const std::string& theirs, const std::string& ratio,
                 const std::string& target) {
    std::snprintf(line, sizeof line, "%-38s %-24s %-24s %-7s %s\n", what.c_str(), ours.c_str(), theirs.c_str(),
                  ratio.c_str(), target.c_str());
    out << line;
  };
  row("measurement", "humanav (common/dds)", "ddsperf", "ratio", "target");
  for (const auto& p : results) {
    double lr = p.latency_ratio(), tr = p.throughput_ratio();
    row(p.payload + " latency median (one-way)", fmt(p.latency_median_us, 1) + " us",
        fmt(p.ddsperf_latency_median_us, 1) + " us", fmt(lr, 2),
        std::string("<= ") + fmt(kLatencyTarget, 2) + (lr <= kLatencyTarget ? "  met" : "  MISSED"));
    row(p.payload + " latency median vs ddsperf waitset", fmt(p.latency_median_us, 1) + " us",
        fmt(p.ddsperf_waitset_latency_median_us, 1) + " us",
        fmt(p.latency_median_us / p.ddsperf_waitset_latency_median_us, 2), "(same dispatch as WaitLoop)");
    row(p.payload + " latency p99 (one-way)", fmt(p.latency_p99_us, 1) + " us", fmt(p.ddsperf_latency_p99_us, 1) + " us",
        fmt(p.latency_p99_us / p.ddsperf_latency_p99_us, 2), "");
    row(p.payload + " throughput", fmt(p.throughput, 0) + "/s " + fmt(mb_per_s(p.throughput), 0) + " MB/s",
        fmt(p.ddsperf_throughput, 0) + "/s " + fmt(mb_per_s(p.ddsperf_throughput), 0) + " MB/s", fmt(tr, 2),
        std::string(">= ") + fmt(kThroughputTarget, 2) + (tr >= kThroughputTarget ? "  met" : "  MISSED"));
  }
  out << "\nddsperf: " << o.ddsperf << " -i " << o.domain << " pong [waitset] | ping size " << kDdsperfSize
      << " [waitset]; sub | pub size " << kDdsperfSize << " (reliable; keep-all data; listener unless waitset)\n";
}

// A flat JSON object written by hand: keys in insertion order, numbers and arrays of numbers.
class JsonObject {
 public:
  void number(const std::string& key, double v) { fields_.emplace_back(key, fmt(v, 3)); }
  void integer(const std::string& key, long long v) { fields_.emplace_back(key, std::to_string(v)); }
  void boolean(const std::string& key, bool v) { fields_.emplace_back(key, v ? "true" : "false"); }
  void string(const std::string& key, const std::string& v) { fields_.emplace_back(key, "\"" + v + "\""); }
  void numbers(const std::string& key, const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i], 3);
    fields_.emplace_back(key, s + "]");
  }
  std::string text() const {
    std::string s = "{\n";
    for (size_t i = 0; i < fields_.size(); ++i)
      s += "  \"" + fields_[i].first + "\": " + fields_[i].second + (i + 1 < fields_.size() ? ",\n" : "\n");
    return s + "}\n";
  }

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

void write_json(const std::string& path, const ComparisonOptions& o, const std::vector<PayloadResult>& results) {
  JsonObject j;
  j.string("benchmark", "dds");
  j.integer("payload_bytes", static_cast<long long>(kPayloadBytes));
  j.integer("rounds", o.rounds);
  j.number("seconds_per_measurement", o.seconds);
  j.integer("domain", o.domain);
  j.string("config", o.config);
  j.boolean("ours_write_batching", o.batch);
  j.boolean("ours_listener_dispatch", o.listener);
  std::vector<double> ddsperf_latency, ddsperf_throughput;
  double worst_latency_ratio = 0, worst_throughput_ratio = 1e9;
  for (const auto& p : results) {
    const std::string& n = p.payload;
    j.number(n + "_latency_median_us", p.latency_median_us);
    j.number(n + "_latency_p99_us", p.latency_p99_us);
    j.number(n + "_ddsperf_latency_median_us", p.ddsperf_latency_median_us);
    j.number(n + "_ddsperf_latency_p99_us", p.ddsperf_latency_p99_us);
    j.number(n + "_latency_ratio", p.latency_ratio());
    j.number(n + "_ddsperf_waitset_latency_median_us", p.ddsperf_waitset_latency_median_us);
    j.number(n + "_latency_ratio_vs_ddsperf_waitset", p.latency_median_us / p.ddsperf_waitset_latency_median_us);
    j.number(n + "_throughput_samples_per_s", p.throughput);
    j.number(n + "_throughput_mb_per_s", mb_per_s(p.throughput));
    j.number(n + "_ddsperf_throughput_samples_per_s", p.ddsperf_throughput);
    j.number(n + "_ddsperf_throughput_mb_per_s", mb_per_s(p.ddsperf_throughput));
    j.number(n + "_throughput_ratio", p.throughput_ratio());
    j.numbers(n + "_latency_median_us_rounds", p.latency_rounds);
    j.numbers(n + "_ddsperf_latency_median_us_rounds", p.ddsperf_latency_rounds);
    j.numbers(n + "_ddsperf_waitset_latency_median_us_rounds", p.ddsperf_waitset_latency_rounds);
    j.numbers(n + "_throughput_samples_per_s_rounds", p.throughput_rounds);
    j.numbers(n + "_ddsperf_throughput_samples_per_s_rounds", p.ddsperf_throughput_rounds);
    ddsperf_latency.insert(ddsperf_latency.end(), p.ddsperf_latency_rounds.begin(), p.ddsperf_latency_rounds.end());
    ddsperf_throughput.insert(ddsperf_throughput.end(), p.ddsperf_throughput_rounds.begin(),
                              p.ddsperf_throughput_rounds.end());
    worst_latency_ratio = std::max(worst_latency_ratio, p.latency_ratio());
    worst_throughput_ratio = std::min(worst_throughput_ratio, p.throughput_ratio());
  }
  // Over every ddsperf run (each payload's rounds had their own, the payload size is the same).
  j.number("ddsperf_latency_median_us", median(ddsperf_latency));
  j.number("ddsperf_throughput_samples_per_s", median(ddsperf_throughput));
  j.number("latency_ratio", worst_latency_ratio);      // the worse payload
  j.number("throughput_ratio", worst_throughput_ratio);
  j.number("latency_ratio_target_max", kLatencyTarget);
  j.number("throughput_ratio_target_min", kThroughputTarget);
  j.boolean("latency_target_met", worst_latency_ratio <= kLatencyTarget);
  j.boolean("throughput_target_met", worst_throughput_ratio >= kThroughputTarget);
  std::ofstream(path) << j.text();
}

}  // namespace

int run_comparison(const ComparisonOptions& options) {
  Comparison comparison(options);
  std::map<std::string, std::vector<RoundResult>> rounds;
  try {
    for (int r = 0; r < options.rounds; ++r)
      for (const auto& payload : options.payloads) rounds[payload].push_back(comparison.round(payload, r));
  } catch (const std::exception& e) {
    std::cerr << "[bench dds] " << e.what() << "\n";
    return 1;
  }
  std::vector<PayloadResult> results;
  for (const auto& payload : options.payloads) results.push_back(combine(payload, rounds[payload]));
  print_table(std::cout, options, results);
  if (!options.json_path.empty()) {
    write_json(options.json_path, options, results);
    std::cout << "results: " << options.json_path << "\n";
  }
  return 0;
}

}  // namespace humanav::bench
