#include "seekd/core/log.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace seekd::log {
namespace {

using nlohmann::json;

TEST(LogTest, ALineIsOneObjectWithTheMessageEscaped) {
  const auto line = JsonLine("2026-12-23T19:40:01.123Z", "warn", "a \"quoted\"\nsecond line",
                             "server/src/x.cpp:12");
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto parsed = json::parse(line);
  EXPECT_EQ(parsed["time"], "2026-12-23T19:40:01.123Z");
  EXPECT_EQ(parsed["level"], "warn");
  EXPECT_EQ(parsed["message"], "a \"quoted\"\nsecond line");
  EXPECT_EQ(parsed["caller"], "server/src/x.cpp:12");
  EXPECT_FALSE(parsed.contains("search"));
  EXPECT_FALSE(parsed.contains("method"));
}

TEST(LogTest, TheSearchIsTheThreadsOrElseTheOneTheMessageNames) {
  EXPECT_EQ(json::parse(JsonLine("t", "info", "search search-12: started", ""))["search"],
            "search-12");
  EXPECT_FALSE(json::parse(JsonLine("t", "info", "a research-12 note", "")).contains("search"));
  {
    const ScopedSearch outer("search-3");
    EXPECT_EQ(json::parse(JsonLine("t", "info", "search search-12: x", ""))["search"], "search-3");
    {
      const ScopedSearch inner("search-4");
      EXPECT_EQ(json::parse(JsonLine("t", "info", "x", ""))["search"], "search-4");
    }
    EXPECT_EQ(json::parse(JsonLine("t", "info", "x", ""))["search"], "search-3");
    std::thread other(
        [] { EXPECT_FALSE(json::parse(JsonLine("t", "i", "x", "")).contains("search")); });
    other.join();
  }
  EXPECT_FALSE(json::parse(JsonLine("t", "info", "x", "")).contains("search"));
}

TEST(LogTest, TheMethodIsTheThreadsUntilCleared) {
  SetMethod("/seekd.v1.SearchService/StartSearch");
  EXPECT_EQ(json::parse(JsonLine("t", "info", "x", ""))["method"],
            "/seekd.v1.SearchService/StartSearch");
  SetMethod("");
  EXPECT_FALSE(json::parse(JsonLine("t", "info", "x", "")).contains("method"));
}

TEST(LogTest, TheDefaultLoggerWritesJsonWithTheCaller) {
  std::ostringstream out;
  auto logger = std::make_shared<spdlog::logger>(
      "json-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  UseFormat(Format::kJson);
  SPDLOG_WARN("search {}: {}", "search-7", "stuck");
  const int line = __LINE__ - 1;
  spdlog::set_default_logger(previous);
  UseFormat(Format::kText);
  const auto parsed = json::parse(out.str());
  EXPECT_EQ(parsed["level"], "warning");
  EXPECT_EQ(parsed["message"], "search search-7: stuck");
  EXPECT_EQ(parsed["search"], "search-7");
  EXPECT_EQ(parsed["caller"], "tests/core/log_test.cpp:" + std::to_string(line));
  EXPECT_EQ(parsed["time"].get<std::string>().size(),
            std::string("2026-12-23T19:40:01.123Z").size());
}

TEST(LogTest, FormatsAreNamedTextOrJson) {
  Format f;
  EXPECT_TRUE(ParseFormat("json", f));
  EXPECT_EQ(f, Format::kJson);
  EXPECT_TRUE(ParseFormat("text", f));
  EXPECT_EQ(f, Format::kText);
  EXPECT_FALSE(ParseFormat("JSON ", f));
}

}  // namespace
}  // namespace seekd::log
