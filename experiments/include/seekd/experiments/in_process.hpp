#pragma once
// One home's seekd in process, for the studies that run real searches on the simulator: a
// database, the search executor and what it needs (no gRPC).

#include <memory>
#include <string>

#include "seekd/core/status.hpp"
#include "seekd/server/executor.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::experiments {

struct InProcessSeekd {
  explicit InProcessSeekd(std::unique_ptr<storage::Database> database)
      : db(std::move(database)),
        models(*db),
        robots(*db, models),
        log(*db),
        executor(*db, costmaps, robots, log) {}
  std::unique_ptr<storage::Database> db;
  server::CostmapCache costmaps;
  server::ObjectModels models;
  server::RobotRegistry robots;
  server::EventLog log;
  server::SearchExecutor executor;
};

// The search's stored record once it has ended (its state polled every 200 us).
[[nodiscard]] Result<storage::SearchRecord> AwaitEnd(storage::SearchRepository& searches,
                                                     const std::string& id);

}  // namespace seekd::experiments
