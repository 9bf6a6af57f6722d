#include "where_command.hpp"

#include <cmath>
#include <iostream>

#include "errors.hpp"
#include "seekd/v1/objects.grpc.pb.h"
#include "table.hpp"

namespace seekd::client {
namespace {

struct WhereArgs {
  std::string object;
  std::string map;
};

void PrintLastSeen(const v1::WhereIsResponse& r) {
  if (!r.has_last_seen()) {
    std::cout << r.object() << ": never seen on map " << r.map_id() << "\n";
    return;
  }
  const v1::Sighting& s = r.last_seen();
  std::cout << r.object() << ": last seen on the " << s.location_name() << " " << Ago(s.age_s())
            << " (" << s.search_id() << ", at " << Fixed(s.position().x(), 2) << ", "
            << Fixed(s.position().y(), 2) << ", confidence " << Fixed(s.confidence(), 2)
            << (s.photo_id().empty() ? "" : ", photo " + s.photo_id()) << ")\n";
}

int Where(const std::shared_ptr<grpc::Channel>& channel, const std::string& server,
          const WhereArgs& args, double timeout_s) {
  v1::WhereIsRequest request;
  request.set_object(args.object);
  request.set_map(args.map);
  v1::WhereIsResponse response;
  auto status = v1::ObjectService::NewStub(channel)->WhereIs(CallContext(timeout_s).get(), request,
                                                             &response);
  if (!status.ok()) return Fail(status, server);
  PrintLastSeen(response);
  std::cout << "map " << response.map_id() << ", learned from " << response.searches()
            << (response.searches() == 1 ? " past search" : " past searches") << "\n";
  Table t({"LOCATION", "LEARNED", "ANNOTATED", "FOUND", "MISSED"});
  for (const auto& l : response.locations()) {
    t.AddRow({l.location_name(), Fixed(l.learned(), 3), Fixed(l.annotated(), 3),
              std::to_string(l.times_found()), std::to_string(l.times_missed())});
  }
  t.Print(std::cout);
  return 0;
}

}  // namespace

std::string Ago(double seconds) {
  if (seconds < 60) return "just now";
  const auto whole = [](double v) { return std::to_string(static_cast<long>(std::floor(v))); };
  if (seconds < 3600) return whole(seconds / 60) + " min ago";
  if (seconds < 2 * 86400) return whole(seconds / 3600) + " h ago";
  return whole(seconds / 86400) + " days ago";
}

void RegisterWhereCommand(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                          const std::string& server, const double& timeout_s,
                          std::function<int()>& command) {
  auto* where = app.add_subcommand(
      "where", "Where an object was last seen, and how likely each place is now (no robot moves)");
  auto args = std::make_shared<WhereArgs>();
  where->add_option("object", args->object, "Object name or id")->required();
  where->add_option("--map", args->map, "Map id or name (default: where it was last seen)");
  where->callback([&command, channel, &server, &timeout_s, args] {
    command = [channel, &server, &timeout_s, args] {
      return Where(channel(), server, *args, timeout_s);
    };
  });
}

}  // namespace seekd::client
