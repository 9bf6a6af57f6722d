#pragma once
// How seekd's programs log: spdlog's default logger, as text for people or as one JSON object a
// line for log shippers (Loki, Fluent Bit, journald's JSON export):
//
//   {"time":"2026-12-23T19:40:01.123Z","level":"info","message":"search search-3: started ...",
//    "search":"search-3","method":"/seekd.v1.SearchService/StartSearch",
//    "caller":"server/src/executor.cpp:106"}
//
// `search` is the search the thread works for (a search's own thread says so with
// ScopedSearch), or else the one a message names first ("search search-3: ..."); `method` is the
// RPC the thread answers (SetMethod). Both are left out when there is none, and `caller` is
// there for the SPDLOG_INFO/WARN/ERROR macros, which every log line of seekd uses.

#include <string>
#include <string_view>

namespace seekd::log {

enum class Format { kText, kJson };

// "text" or "json"; false for anything else.
bool ParseFormat(std::string_view name, Format& out);

// Sets the default logger's format; the text pattern is "2026-12-23T19:40:01.123 info ...".
void UseFormat(Format format);

// The search this thread works for, until the end of the scope.
class ScopedSearch {
 public:
  explicit ScopedSearch(std::string search_id);
  ~ScopedSearch();
  ScopedSearch(const ScopedSearch&) = delete;
  ScopedSearch& operator=(const ScopedSearch&) = delete;

 private:
  std::string previous_;
};

// The RPC this thread answers from now on ("" for none): the server's interceptor sets it as a
// request arrives and clears it as its status is sent, on the thread that runs the handler.
void SetMethod(std::string_view method);

// One log line as JSON (without the newline), as UseFormat(kJson) writes it; for tests.
std::string JsonLine(std::string_view time, std::string_view level, std::string_view message,
                     std::string_view caller);

}  // namespace seekd::log
