#pragma once
// The load generator's options, its report (a latency histogram's percentiles) and the helpers
// its runs share: channels, the server's threads and CPU time.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::load {

struct Options {
  std::string target = "127.0.0.1:50051";
  std::string method = "ListMaps";
  int concurrency = 8;
  int connections = 1;  // channels, each its own HTTP/2 connection; slots share them round-robin
  double duration_s = 5;
  double warmup_s = 1;
  std::string token;  // sent as "authorization: Bearer <token>" when set
  std::string json_path;
  std::string label;  // a name for this run in the JSON, e.g. "seekd" or "baseline"
  // Method parameters.
  std::string map = "arena";
  std::vector<std::string> targets = {"glasses"};
  std::string cost = "NORMAL";
  std::string prefix = "load-";        // CreateObject: names are prefix + a counter
  std::vector<std::string> locations;  // SetPrior: location ids to cycle through
  std::string search;                  // WatchSearch: the search to watch
  int watchers = 100;                  // WatchSearch: streams
  std::vector<std::string> robots;     // Searches: one searcher per robot
  int server_pid = 0;                  // when set: the server's threads and CPU are sampled
};

void AddFlags(CLI::App& app, Options& o);

struct Report {
  std::string method;
  int concurrency = 0;
  double duration_s = 0;
  long count = 0;  // calls (or events delivered) measured
  long errors = 0;
  std::string first_error;
  double rate_per_s = 0;
  double p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0;
  nlohmann::json extra = nlohmann::json::object();
};

// Percentiles of `latencies_ms` (sorted here), the rate over `duration_s`.
Report MakeReport(const std::string& method, int concurrency, double duration_s,
                  std::vector<double>& latencies_ms, long errors);
// Prints the report, writes its JSON when --json is set; false when nothing succeeded or a
// call failed.
bool Print(const Report& report, const Options& o);

// The i-th channel to the target: channels with different i never share a connection.
std::shared_ptr<grpc::Channel> OpenChannel(const Options& o, int i);
// A context with the token's metadata and a deadline `deadline_s` away (none when 0).
void Prepare(grpc::ClientContext& ctx, const Options& o, double deadline_s);

// The server process's thread count and CPU seconds (user + system), from /proc.
struct ProcessSample {
  int threads = 0;
  double cpu_s = 0;
  double rss_mb = 0;
};
ProcessSample SampleProcess(int pid);

Result<Report> RunWatch(const Options& o);
Result<Report> RunSearches(const Options& o);

}  // namespace seekd::load
