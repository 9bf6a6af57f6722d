#pragma once
// Reading a search's events over gRPC, as a client watching it does.

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <string>
#include <vector>

#include "seekd/v1/search.grpc.pb.h"

namespace seekd::testing {

// The search's events after `after` up to its end (at most `max`, then the stream is
// cancelled), within 60 s. `status` receives how the stream ended.
inline std::vector<v1::SearchEvent> WatchEvents(v1::SearchService::Stub& search,
                                                const std::string& id, std::int64_t after = 0,
                                                size_t max = 1000000,
                                                grpc::Status* status = nullptr) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::WatchSearchRequest request;
  request.set_id(id);
  request.set_after_sequence(after);
  auto reader = search.WatchSearch(&ctx, request);
  std::vector<v1::SearchEvent> events;
  for (v1::SearchEvent e; events.size() < max && reader->Read(&e);) events.push_back(e);
  if (events.size() >= max) ctx.TryCancel();
  const grpc::Status ended = reader->Finish();
  if (status) *status = ended;
  return events;
}

}  // namespace seekd::testing
