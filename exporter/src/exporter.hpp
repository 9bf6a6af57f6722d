#pragma once
// seekd-export: follows every search's events on one seekd and writes them to PostgreSQL.
//
// What is stored in PostgreSQL is the only state: at start the exporter reads, per search, the
// last sequence stored there and whether its FINISHED event is, then watches each unfinished
// search from that sequence on. One writer commits the rows in the order they arrived, so that
// what PostgreSQL holds of a search is always its first events with no gap; a restart of either
// side therefore resumes where the last commit ended, and a row written twice is kept once.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "postgres.hpp"
#include "rows.hpp"
#include "seekd/v1/search.grpc.pb.h"

namespace seekd::exporter {

struct ExportOptions {
  double poll_s = 0.05;     // how often the list of searches is read for new ones
  double retry_s = 1.0;     // first wait before trying seekd or PostgreSQL again (doubles to 30 s)
  std::size_t batch = 500;  // rows per transaction at most
  std::size_t queue = 20000;   // rows held in memory at most; watchers wait beyond it
  bool create_schema = false;  // make the table first (when missing), retried as the rest
};

class Exporter {
 public:
  Exporter(std::shared_ptr<grpc::Channel> seekd, Postgres& postgres, ExportOptions options);
  ~Exporter();

  // Exports until Stop(); the rows already read are committed before it returns.
  void Run();
  void Stop();  // from any thread (a signal's waiter)

 private:
  struct Follower {
    std::thread thread;
    std::unique_ptr<grpc::ClientContext> context;  // guarded by mutex_
    bool done = false;
  };

  std::map<std::string, Stored> ReadStored();
  bool Discover(std::map<std::string, Stored>& stored);
  void Follow(v1::Search search, std::int64_t after);
  bool WatchOnce(const v1::Search& search, std::int64_t& after);
  void Push(EventRow row);
  void WriteLoop();
  bool WaitOrStop(double seconds);
  void JoinFinished();

  std::unique_ptr<v1::SearchService::Stub> stub_;
  Postgres& postgres_;
  ExportOptions options_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<EventRow> queue_;
  std::map<std::string, Follower> followers_;
  std::set<std::string> finished_;  // searches whose every event is queued or stored
  bool stopping_ = false;
  bool seekd_down_ = false;  // the discovery thread's own
  bool backlog_ = false;     // the discovery thread's own: searches left for a later pass
};

}  // namespace seekd::exporter
