#include "seekd/server/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "seekd/core/status.hpp"

namespace seekd::server {
namespace {

// Robot seconds: a search's length and the time to a find, from seconds to an hour.
const std::vector<double> kSearchSeconds = {10, 30, 60, 120, 300, 600, 1200, 1800, 3600};
// Wall seconds an RPC takes to answer (a WatchSearch: how long it was watched).
const std::vector<double> kRpcSeconds = {0.001, 0.005, 0.01, 0.05, 0.1, 0.5, 1, 5, 30, 300};
const std::vector<double> kDetectorSeconds = {0.001, 0.005, 0.01, 0.025, 0.05, 0.1,
                                              0.25,  0.5,   1,    2.5,   5,    10};

// A label value as the format quotes it: backslash, double quote and newline escaped.
std::string Quoted(const std::string& value) {
  std::string out;
  for (const char c : value) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

std::string LabelText(const Metrics::Labels& labels, const std::string& le = "") {
  std::string out;
  for (const auto& [name, value] : labels) {
    out += fmt::format("{}{}=\"{}\"", out.empty() ? "" : ",", name, Quoted(value));
  }
  if (!le.empty()) out += fmt::format("{}le=\"{}\"", out.empty() ? "" : ",", le);
  return out.empty() ? "" : "{" + out + "}";
}

// A sample's value: integers without a fraction, others as Go's %g would.
std::string Number(double v) {
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  if (std::isnan(v)) return "NaN";
  if (v == std::floor(v) && std::abs(v) < 1e15) return fmt::format("{:.0f}", v);
  return fmt::format("{}", v);
}

}  // namespace

Metrics::Metrics() {
  Declare("seekd_build_info", Type::kGauge, "seekd's version (always 1).");
  Declare("seekd_searches_started_total", Type::kCounter, "Searches started, by cost function.");
  Declare("seekd_searches_ended_total", Type::kCounter,
          "Searches ended, by final state and cost function.");
  Declare("seekd_search_duration_seconds", Type::kHistogram,
          "Robot time from a search's start to its end, by final state.", kSearchSeconds);
  Declare("seekd_time_to_find_seconds", Type::kHistogram,
          "Robot time from a search's start to each target's first accepted detection.",
          kSearchSeconds);
  Declare("seekd_recoveries_total", Type::kCounter,
          "Recoveries after failed navigations (RECOVERY events), by robot.");
  Declare("seekd_events_stored_total", Type::kCounter, "Search events stored.");
  Declare("seekd_watchers", Type::kGauge, "Open WatchSearch streams (the web app's included).");
  Declare("seekd_rpcs_total", Type::kCounter, "RPCs answered, by method and status code.");
  Declare("seekd_rpc_duration_seconds", Type::kHistogram,
          "Wall time from an RPC's arrival to its status, by method.", kRpcSeconds);
  Declare("seekd_detector_seconds", Type::kHistogram,
          "Wall time of one detection attempt (a look), by robot.", kDetectorSeconds);
  Declare("seekd_robot_busy", Type::kGauge, "1 while the robot runs a search, else 0.");
  Declare("seekd_database_bytes", Type::kGauge, "The SQLite file's size and its WAL's, by file.");
  Read("seekd_build_info", [] { return Samples{{{{"version", SEEKD_VERSION}}, 1}}; });
}

void Metrics::Declare(std::string name, Type type, std::string help, std::vector<double> bounds) {
  index_[name] = families_.size();
  families_.push_back({std::move(name), std::move(help), type, std::move(bounds), {}, {}});
}

Metrics::Family& Metrics::Get(const std::string& name) { return families_.at(index_.at(name)); }

void Metrics::Count(const std::string& family, const Labels& labels, double by) {
  std::scoped_lock lock(mutex_);
  Get(family).series[labels].value += by;
}

void Metrics::Observe(const std::string& family, const Labels& labels, double value) {
  std::scoped_lock lock(mutex_);
  Family& f = Get(family);
  Series& s = f.series[labels];
  s.buckets.resize(f.bounds.size());
  const auto bucket = std::lower_bound(f.bounds.begin(), f.bounds.end(), value);
  if (bucket != f.bounds.end()) ++s.buckets[static_cast<std::size_t>(bucket - f.bounds.begin())];
  s.sum += value;
  ++s.count;
}

void Metrics::Read(const std::string& family, Reader reader) {
  std::scoped_lock lock(mutex_);
  Get(family).reader = std::move(reader);
}

void Metrics::SearchStarted(const std::string& search_id, const std::string& robot_id,
                            const std::string& cost_function) {
  Count("seekd_searches_started_total", {{"cost_function", cost_function}});
  std::scoped_lock lock(mutex_);
  running_[search_id] = {robot_id, cost_function, {}};
}

void Metrics::EventStored(const std::string& search_id, const v1::SearchEvent& event) {
  Count("seekd_events_stored_total", {});
  std::string robot_id, cost_function;  // the run's labels, not its finds
  int firsts = 0;
  {
    std::scoped_lock lock(mutex_);
    Running& run = running_[search_id];
    for (const auto& d : event.detections()) {
      if (d.accepted() && run.found.insert(d.object()).second) ++firsts;
    }
    robot_id = run.robot_id;
    cost_function = run.cost_function;
    if (event.kind() == v1::SearchEvent::FINISHED) running_.erase(search_id);
  }
  if (event.kind() == v1::SearchEvent::RECOVERY) {
    Count("seekd_recoveries_total", {{"robot", robot_id}});
  }
  for (int i = 0; i < firsts; ++i) Observe("seekd_time_to_find_seconds", {}, event.elapsed_s());
  if (event.kind() != v1::SearchEvent::FINISHED) return;
  const std::string state = v1::SearchState_Name(event.state());
  Count("seekd_searches_ended_total", {{"state", state}, {"cost_function", cost_function}});
  Observe("seekd_search_duration_seconds", {{"state", state}}, event.elapsed_s());
}

void Metrics::RpcAnswered(const std::string& method, int grpc_code, double seconds) {
  const std::string code(ToString(static_cast<StatusCode>(grpc_code)));
  Count("seekd_rpcs_total", {{"method", method}, {"code", code}});
  Observe("seekd_rpc_duration_seconds", {{"method", method}}, seconds);
}

void Metrics::DetectorAnswered(const std::string& robot_id, double seconds) {
  Observe("seekd_detector_seconds", {{"robot", robot_id}}, seconds);
}

void Metrics::Write(const Family& f, const Samples& gauges, std::string& out) {
  static constexpr const char* kTypes[] = {"counter", "gauge", "histogram"};
  out += fmt::format("# HELP {} {}\n# TYPE {} {}\n", f.name, f.help, f.name,
                     kTypes[static_cast<int>(f.type)]);
  for (const auto& [labels, value] : gauges) {
    out += fmt::format("{}{} {}\n", f.name, LabelText(labels), Number(value));
  }
  for (const auto& [labels, s] : f.series) {
    if (f.type != Type::kHistogram) {
      out += fmt::format("{}{} {}\n", f.name, LabelText(labels), Number(s.value));
      continue;
    }
    double cumulative = 0;
    for (std::size_t i = 0; i < f.bounds.size(); ++i) {
      cumulative += s.buckets[i];
      out += fmt::format("{}_bucket{} {}\n", f.name, LabelText(labels, Number(f.bounds[i])),
                         Number(cumulative));
    }
    out += fmt::format("{}_bucket{} {}\n", f.name, LabelText(labels, "+Inf"), Number(s.count));
    out += fmt::format("{}_sum{} {}\n", f.name, LabelText(labels), Number(s.sum));
    out += fmt::format("{}_count{} {}\n", f.name, LabelText(labels), Number(s.count));
  }
}

std::string Metrics::Text() const {
  // The gauges are read first, outside the lock (a reader may take locks of its own).
  std::vector<Reader> readers;
  {
    std::scoped_lock lock(mutex_);
    for (const auto& f : families_) readers.push_back(f.reader);
  }
  std::vector<Samples> gauges;
  for (const auto& read : readers) gauges.push_back(read ? read() : Samples{});
  std::string out;
  std::scoped_lock lock(mutex_);
  for (std::size_t i = 0; i < families_.size(); ++i) Write(families_[i], gauges[i], out);
  return out;
}

}  // namespace seekd::server
