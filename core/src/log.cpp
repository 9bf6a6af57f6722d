#include "seekd/core/log.hpp"

#include <fmt/chrono.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <regex>

namespace seekd::log {
namespace {

thread_local std::string t_search;
thread_local std::string t_method;

constexpr const char* kTextPattern = "%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v";

// The search a message names first: "search search-12: ..." or "... of search-12".
std::string SearchNamed(std::string_view message) {
  static const std::regex kSearch(R"(\b(search-[0-9]+)\b)");
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_search(message.begin(), message.end(), m, kSearch)) return {};
  return m[1].str();
}

std::string Time(spdlog::log_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03}Z", fmt::gmtime(spdlog::log_clock::to_time_t(t)),
                     ms);
}

// A source path from the repository's root: the compiler's -fmacro-prefix-map strips the root
// of an absolute path; a build folder inside the clone names sources as "../server/...".
std::string_view Relative(std::string_view path) {
  while (path.substr(0, 3) == "../") path.remove_prefix(3);
  return path;
}

class JsonFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const std::string_view message(msg.payload.data(), msg.payload.size());
    const auto level = spdlog::level::to_string_view(msg.level);
    std::string caller;
    if (!msg.source.empty())
      caller = fmt::format("{}:{}", Relative(msg.source.filename), msg.source.line);
    const std::string line =
        JsonLine(Time(msg.time), std::string_view(level.data(), level.size()), message, caller);
    dest.append(line.data(), line.data() + line.size());
    dest.push_back('\n');
  }
  std::unique_ptr<spdlog::formatter> clone() const override {
    return std::make_unique<JsonFormatter>();
  }
};

}  // namespace

bool ParseFormat(std::string_view name, Format& out) {
  if (name == "text") {
    out = Format::kText;
  } else if (name == "json") {
    out = Format::kJson;
  } else {
    return false;
  }
  return true;
}

void UseFormat(Format format) {
  if (format == Format::kJson) {
    spdlog::set_formatter(std::make_unique<JsonFormatter>());
  } else {
    spdlog::set_pattern(kTextPattern);
  }
}

std::string JsonLine(std::string_view time, std::string_view level, std::string_view message,
                     std::string_view caller) {
  nlohmann::ordered_json line;
  line["time"] = time;
  line["level"] = level;
  line["message"] = message;
  const std::string search = t_search.empty() ? SearchNamed(message) : t_search;
  if (!search.empty()) line["search"] = search;
  if (!t_method.empty()) line["method"] = t_method;
  if (!caller.empty()) line["caller"] = caller;
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

ScopedSearch::ScopedSearch(std::string search_id) : previous_(std::move(t_search)) {
  t_search = std::move(search_id);
}
ScopedSearch::~ScopedSearch() { t_search = std::move(previous_); }

void SetMethod(std::string_view method) { t_method.assign(method); }

}  // namespace seekd::log
