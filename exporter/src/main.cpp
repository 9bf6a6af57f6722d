// seekd-export: every search's events from one seekd into PostgreSQL, one row per event keyed
// by (home, search, sequence), resuming after what PostgreSQL already holds (docs/operations.md).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "access.hpp"
#include "exporter.hpp"
#include "seekd/core/log.hpp"

namespace {

using seekd::exporter::ExportError;

struct Flags {
  std::string server = "127.0.0.1:50051";
  std::string postgres, home = "home", log_level = "info", log_format = "text";
  seekd::client::AccessOptions access;
  seekd::exporter::ExportOptions options;
  bool print_schema = false, check = false;
};

void AddFlags(CLI::App& app, Flags& f) {
  app.add_option("--server", f.server, "seekd's gRPC address, host:port")->capture_default_str();
  seekd::client::AddAccessFlags(app, f.access);
  app.add_option("--postgres", f.postgres,
                 "PostgreSQL, as a libpq connection string or URI, e.g. "
                 "'host=db.local dbname=seekd user=seekd' (the password from PGPASSWORD or "
                 "~/.pgpass); default: SEEKD_EXPORT_POSTGRES");
  app.add_option("--home", f.home, "This home's name in every row (home, search, sequence)")
      ->capture_default_str();
  app.add_flag("--create-schema", f.options.create_schema,
               "Create the seekd_events table (and its index) if missing, then export");
  app.add_flag("--print-schema", f.print_schema, "Print the table's SQL and exit");
  app.add_flag("--check", f.check,
               "Check that seekd answers and PostgreSQL holds the table, then exit (0 when both "
               "do)");
  app.add_option("--poll-s", f.options.poll_s, "How often to look for new searches, s")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 60.0));
  app.add_option("--retry-s", f.options.retry_s,
                 "First wait before trying seekd or PostgreSQL again, s (it doubles up to 30)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 30.0));
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  app.add_option("--log-format", f.log_format, "text, or json (one object a line)")
      ->capture_default_str();
}

// Exit code 0 when seekd answers and PostgreSQL has the table; the reason on stderr otherwise.
int Check(seekd::v1::SearchService::Stub& seekd, seekd::exporter::Postgres& postgres,
          const Flags& f) {
  seekd::v1::ListSearchesRequest request;
  request.set_page_size(1);
  seekd::v1::ListSearchesResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  if (const auto s = seekd.ListSearches(&context, request, &response); !s.ok()) {
    std::cerr << "seekd-export: seekd at " << f.server << " does not answer: " << s.error_message()
              << "\n";
    return 3;
  }
  try {
    if (f.options.create_schema) postgres.CreateSchema();
    const auto stored = postgres.StoredSearches();
    std::cout << "seekd at " << f.server << " answers; " << postgres.Describe() << " holds "
              << stored.size() << " searches of home '" << f.home << "'\n";
    return 0;
  } catch (const ExportError& e) {
    std::cerr << "seekd-export: " << e.what() << "\n";
    return 1;
  }
}

int Export(std::shared_ptr<grpc::Channel> channel, seekd::exporter::Postgres& postgres,
           const Flags& f) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  seekd::exporter::Exporter exporter(std::move(channel), postgres, f.options);
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    SPDLOG_INFO("seekd-export received {}, stopping", signal == SIGINT ? "SIGINT" : "SIGTERM");
    exporter.Stop();
  });
  SPDLOG_INFO("exporting the events of seekd at {} as home '{}'", f.server, f.home);
  exporter.Run();
  pthread_kill(waiter.native_handle(), SIGTERM);  // a waiter still waiting ends too
  waiter.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seekd-export: every search's events from seekd into PostgreSQL"};
  Flags f;
  AddFlags(app, f);
  CLI11_PARSE(app, argc, argv);
  if (f.print_schema) {
    std::cout << seekd::exporter::kSchema;
    return 0;
  }
  seekd::log::Format format;
  const auto level = spdlog::level::from_str(f.log_level);
  if (!seekd::log::ParseFormat(f.log_format, format) ||
      (level == spdlog::level::off && f.log_level != "off")) {
    std::cerr << "seekd-export: --log-format must be text or json, --log-level a level\n";
    return 2;
  }
  spdlog::set_level(level);
  seekd::log::UseFormat(format);
  if (f.postgres.empty()) {
    if (const char* env = std::getenv("SEEKD_EXPORT_POSTGRES")) f.postgres = env;
  }
  // libpq waits for a connection without end by default: a host that drops packets would hold
  // every retry. The connection string's connect_timeout, or PGCONNECT_TIMEOUT, still wins.
  setenv("PGCONNECT_TIMEOUT", "10", 0);
  if (f.postgres.empty()) {
    std::cerr << "seekd-export: say where PostgreSQL is: --postgres or SEEKD_EXPORT_POSTGRES\n";
    return 2;
  }
  std::string error;
  const auto credentials = seekd::client::ChannelCredentials(f.access, f.server, error);
  if (!credentials) {
    std::cerr << "seekd-export: " << error << "\n";
    return 2;
  }
  auto channel = grpc::CreateChannel(f.server, credentials);
  seekd::exporter::Postgres postgres(f.postgres, f.home);
  if (f.check) {
    auto stub = seekd::v1::SearchService::NewStub(channel);
    return Check(*stub, postgres, f);
  }
  return Export(std::move(channel), postgres, f);
}
