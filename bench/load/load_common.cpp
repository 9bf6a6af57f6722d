#include "load_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <vector>

namespace seekd::load {

void AddFlags(CLI::App& app, Options& o) {
  app.add_option("--target", o.target, "seekd's gRPC address");
  app.add_option("--method", o.method,
                 "ListMaps, GetMap, ListLocations, PlanSearch, CreateObject, SetPrior, "
                 "WatchSearch or Searches");
  app.add_option("-c,--concurrency", o.concurrency, "calls in flight")->check(CLI::Range(1, 4096));
  app.add_option("--connections", o.connections, "HTTP/2 connections")->check(CLI::Range(1, 256));
  app.add_option("-d,--duration", o.duration_s, "measured seconds (the last one given)")
      ->check(CLI::Range(0.1, 3600.0))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("-w,--warmup", o.warmup_s, "seconds before measuring")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--token", o.token, "a bearer token");
  app.add_option("--json", o.json_path, "write the report as JSON to this file ('-': stdout)");
  app.add_option("--label", o.label, "a name for this run in the report");
  app.add_option("--map", o.map, "the map (GetMap, ListLocations, PlanSearch, Searches)");
  app.add_option("--targets", o.targets, "objects (PlanSearch, Searches; SetPrior: the first)")
      ->delimiter(',');
  app.add_option("--cost", o.cost, "PlanSearch's cost function: NORMAL or EXPECTED_TIME");
  app.add_option("--prefix", o.prefix, "CreateObject: the names' prefix");
  app.add_option("--locations", o.locations, "SetPrior: location ids")->delimiter(',');
  app.add_option("--search", o.search, "WatchSearch: the search to watch");
  app.add_option("--watchers", o.watchers, "WatchSearch: streams")->check(CLI::Range(1, 100000));
  app.add_option("--robots", o.robots, "Searches: robot ids, one searcher each")->delimiter(',');
  app.add_option("--server-pid", o.server_pid, "sample this process's threads and CPU time");
}

Report MakeReport(const std::string& method, int concurrency, double duration_s,
                  std::vector<double>& latencies_ms, long errors) {
  Report r;
  r.method = method;
  r.concurrency = concurrency;
  r.duration_s = duration_s;
  r.count = static_cast<long>(latencies_ms.size());
  r.errors = errors;
  r.rate_per_s = duration_s > 0 ? r.count / duration_s : 0;
  if (latencies_ms.empty()) return r;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * latencies_ms.size())) - 1;
    return latencies_ms[std::min(i, latencies_ms.size() - 1)];
  };
  r.p50_ms = at(0.50);
  r.p90_ms = at(0.90);
  r.p99_ms = at(0.99);
  r.max_ms = latencies_ms.back();
  return r;
}

namespace {

nlohmann::json ToJson(const Report& r, const Options& o) {
  nlohmann::json j = {
      {"label", o.label},
      {"method", r.method},
      {"concurrency", r.concurrency},
      {"connections", o.connections},
      {"duration_s", r.duration_s},
      {"count", r.count},
      {"errors", r.errors},
      {"rate_per_s", r.rate_per_s},
      {"latency_ms", {{"p50", r.p50_ms}, {"p90", r.p90_ms}, {"p99", r.p99_ms}, {"max", r.max_ms}}}};
  if (!r.first_error.empty()) j["first_error"] = r.first_error;
  for (const auto& [k, v] : r.extra.items()) j[k] = v;
  return j;
}

}  // namespace

bool Print(const Report& r, const Options& o) {
  const nlohmann::json j = ToJson(r, o);
  if (o.json_path == "-") {
    std::cout << j.dump() << "\n";
  } else {
    std::printf("%s %s: c=%d %ld in %.1f s = %.0f/s, errors %ld\n", o.label.c_str(),
                r.method.c_str(), r.concurrency, r.count, r.duration_s, r.rate_per_s, r.errors);
    std::printf("  latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", r.p50_ms, r.p90_ms,
                r.p99_ms, r.max_ms);
    if (!r.extra.empty()) std::printf("  %s\n", r.extra.dump().c_str());
    if (!r.first_error.empty()) std::printf("  first error: %s\n", r.first_error.c_str());
    if (!o.json_path.empty()) std::ofstream(o.json_path) << j.dump(2) << "\n";
  }
  return r.count > 0 && r.errors == 0;
}

std::shared_ptr<grpc::Channel> OpenChannel(const Options& o, int i) {
  grpc::ChannelArguments args;
  // Channels with different arguments get different subchannels, hence connections.
  args.SetInt("seekd.loadgen.channel", i);
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetMaxReceiveMessageSize(64 << 20);
  auto channel = grpc::CreateCustomChannel(o.target, grpc::InsecureChannelCredentials(), args);
  // Every channel lives until the process exits: a load generator has no use for closing one,
  // and a run once aborted in gRPC's teardown ("ref_counted.h:183 assertion failed: prior > 0")
  // as a WatchSearch row over 10 connections ended and dropped its channels (seen once under CI
  // load, not reproduced in 60 runs by hand).
  static std::mutex mutex;
  static auto* kept = new std::vector<std::shared_ptr<grpc::Channel>>;
  std::scoped_lock lock(mutex);
  kept->push_back(channel);
  return channel;
}

void Prepare(grpc::ClientContext& ctx, const Options& o, double deadline_s) {
  if (!o.token.empty()) ctx.AddMetadata("authorization", "Bearer " + o.token);
  if (deadline_s > 0) {
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::duration<double>(deadline_s)));
  }
}

ProcessSample SampleProcess(int pid) {
  ProcessSample s;
  if (pid <= 0) return s;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Threads:", 0) == 0) s.threads = std::stoi(line.substr(8));
    if (line.rfind("VmRSS:", 0) == 0) s.rss_mb = std::stod(line.substr(6)) / 1024;
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), {});
  if (text.rfind(')') == std::string::npos || text.rfind(')') + 2 > text.size()) return s;
  // Fields after the command's closing parenthesis: state is field 3, utime 14, stime 15.
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::vector<std::string> fields{std::istream_iterator<std::string>(rest), {}};
  if (fields.size() > 12) {
    const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
    s.cpu_s = (std::stod(fields[11]) + std::stod(fields[12])) / tick;
  }
  return s;
}

}  // namespace seekd::load
