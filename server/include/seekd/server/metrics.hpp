#pragma once
// seekd's metrics for an operator's Prometheus (docs/operations.md): counters and histograms
// kept as things happen, gauges read at each scrape, written in Prometheus' text exposition
// format (0.0.4). Debian packages no Prometheus client for C++, and the format is a page of text.

#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "seekd/v1/search.pb.h"

namespace seekd::server {

class Metrics {
 public:
  // Label names and values, in the order written.
  using Labels = std::vector<std::pair<std::string, std::string>>;
  // A gauge's samples: each series' labels and value.
  using Samples = std::vector<std::pair<Labels, double>>;
  // A gauge's samples, read at each scrape (quick, and without taking a lock Text() holds).
  using Reader = std::function<Samples()>;

  // With seekd's families declared (the table in metrics.cpp) and seekd_build_info set.
  Metrics();

  // Adds to a counter; records one value of a histogram. The family must be declared.
  void Count(const std::string& family, const Labels& labels, double by = 1);
  void Observe(const std::string& family, const Labels& labels, double value);
  // The gauge's reader, replacing any earlier one.
  void Read(const std::string& family, Reader reader);

  // What happened, in seekd's words.
  void SearchStarted(const std::string& search_id, const std::string& robot_id,
                     const std::string& cost_function);
  // An event stored: counted, and a search's first find of each target, its recoveries and its
  // end read from it.
  void EventStored(const std::string& search_id, const v1::SearchEvent& event);
  void RpcAnswered(const std::string& method, int grpc_code, double seconds);
  void DetectorAnswered(const std::string& robot_id, double seconds);

  // Every family, in the order declared, each series in label order.
  std::string Text() const;

 private:
  enum class Type { kCounter, kGauge, kHistogram };
  struct Series {
    double value = 0;             // a counter's
    std::vector<double> buckets;  // a histogram's counts per upper bound (not cumulative)
    double sum = 0;
    double count = 0;
  };
  struct Family {
    std::string name, help;
    Type type = Type::kCounter;
    std::vector<double> bounds;  // a histogram's bucket upper bounds, increasing
    std::map<Labels, Series> series;
    Reader reader;  // a gauge's
  };
  struct Running {  // what a search's events are labelled with and what it has found
    std::string robot_id, cost_function;
    std::set<std::string> found;
  };
  void Declare(std::string name, Type type, std::string help, std::vector<double> bounds = {});
  Family& Get(const std::string& name);  // under mutex_
  static void Write(const Family& f, const Samples& gauges, std::string& out);

  mutable std::mutex mutex_;
  std::vector<Family> families_;
  std::map<std::string, std::size_t> index_;  // family name -> families_ position
  std::map<std::string, Running> running_;    // by search id
};

}  // namespace seekd::server
