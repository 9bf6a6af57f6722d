#include "exporter.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

namespace seekd::exporter {
namespace {

constexpr int kPageSize = 100;
constexpr std::size_t kMaxFollowers = 64;  // searches watched at once (a backlog waits its turn)
constexpr double kMaxRetryS = 30;

double Backoff(double wait) { return std::min(wait * 2, kMaxRetryS); }

}  // namespace

Exporter::Exporter(std::shared_ptr<grpc::Channel> seekd, Postgres& postgres, ExportOptions options)
    : stub_(v1::SearchService::NewStub(std::move(seekd))), postgres_(postgres), options_(options) {}

Exporter::~Exporter() {
  Stop();
  for (auto& [id, f] : followers_) {
    if (f.thread.joinable()) f.thread.join();
  }
}

void Exporter::Stop() {
  std::scoped_lock lock(mutex_);
  stopping_ = true;
  for (auto& [id, f] : followers_) {
    if (f.context) f.context->TryCancel();
  }
  changed_.notify_all();
}

// True once Stop() was called; otherwise waits `seconds` first.
bool Exporter::WaitOrStop(double seconds) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return stopping_; });
}

void Exporter::Run() {
  auto stored = ReadStored();
  std::thread writer(&Exporter::WriteLoop, this);
  while (!WaitOrStop(options_.poll_s)) {
    if (!Discover(stored)) WaitOrStop(options_.retry_s);
    JoinFinished();
  }
  std::vector<std::thread> threads;
  {
    std::scoped_lock lock(mutex_);
    for (auto& [id, f] : followers_) threads.push_back(std::move(f.thread));
  }
  for (auto& t : threads) t.join();
  writer.join();
}

// What PostgreSQL already holds, asked until it answers (or the exporter is stopped).
std::map<std::string, Stored> Exporter::ReadStored() {
  for (double wait = options_.retry_s;; wait = Backoff(wait)) {
    try {
      if (options_.create_schema) postgres_.CreateSchema();
      auto stored = postgres_.StoredSearches();
      SPDLOG_INFO("{} holds {} searches of this home", postgres_.Describe(), stored.size());
      return stored;
    } catch (const ExportError& e) {
      SPDLOG_ERROR("{}; trying again in {:g} s", e.what(), wait);
    }
    if (WaitOrStop(wait)) return {};
  }
}

// Starts a follower for each search not yet followed nor finished, newest first; pages on while
// a page holds new ones (or a backlog is left). False when seekd did not answer.
bool Exporter::Discover(std::map<std::string, Stored>& stored) {
  std::string page;
  bool complete = true;
  do {
    v1::ListSearchesRequest request;
    request.set_page_size(kPageSize);
    request.set_page_token(page);
    v1::ListSearchesResponse response;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    const auto status = stub_->ListSearches(&context, request, &response);
    if (!status.ok()) {
      if (!seekd_down_) SPDLOG_WARN("seekd does not answer: {}", status.error_message());
      seekd_down_ = true;
      return false;
    }
    if (seekd_down_) SPDLOG_INFO("seekd answers again");
    seekd_down_ = false;
    bool any_new = false;
    std::scoped_lock lock(mutex_);
    for (const auto& search : response.searches()) {
      const std::string& id = search.id();
      if (followers_.count(id) || finished_.count(id)) continue;
      any_new = true;
      const auto s = stored.find(id);
      if (s != stored.end() && s->second.finished) {
        finished_.insert(id);
        stored.erase(s);
        continue;
      }
      if (followers_.size() >= kMaxFollowers) {
        complete = false;
        continue;
      }
      const std::int64_t after = s == stored.end() ? 0 : s->second.last_sequence;
      if (s != stored.end()) stored.erase(s);
      followers_[id].thread = std::thread(&Exporter::Follow, this, search, after);
    }
    if (!any_new && !backlog_) break;
    page = response.next_page_token();
  } while (!page.empty());
  backlog_ = !complete;
  return true;
}

void Exporter::JoinFinished() {
  std::vector<std::thread> done;
  {
    std::scoped_lock lock(mutex_);
    for (auto it = followers_.begin(); it != followers_.end();) {
      if (!it->second.done) {
        ++it;
        continue;
      }
      done.push_back(std::move(it->second.thread));
      it = followers_.erase(it);
    }
  }
  for (auto& t : done) t.join();
}

// One search, watched from `after` until its FINISHED event (again after each failure).
void Exporter::Follow(v1::Search search, std::int64_t after) {
  SPDLOG_INFO("search {}: exporting its events after {}", search.id(), after);
  for (double wait = options_.retry_s; !WatchOnce(search, after); wait = Backoff(wait)) {
    if (WaitOrStop(wait)) break;
  }
  std::scoped_lock lock(mutex_);
  followers_[search.id()].done = true;
}

// True when there is nothing more to read: the FINISHED event queued, an unknown search, or a
// stop. `after` moves on with each event queued.
bool Exporter::WatchOnce(const v1::Search& search, std::int64_t& after) {
  grpc::ClientContext* context = nullptr;
  {
    std::scoped_lock lock(mutex_);
    if (stopping_) return true;
    auto& f = followers_[search.id()];
    f.context = std::make_unique<grpc::ClientContext>();
    context = f.context.get();
  }
  v1::WatchSearchRequest request;
  request.set_id(search.id());
  request.set_after_sequence(after);
  auto reader = stub_->WatchSearch(context, request);
  v1::SearchEvent event;
  bool finished = false;
  while (reader->Read(&event)) {
    if (event.sequence() <= after) continue;
    after = event.sequence();
    finished = event.kind() == v1::SearchEvent::FINISHED;
    Push(ToRow(search, event));
  }
  const auto status = reader->Finish();
  std::scoped_lock lock(mutex_);
  followers_[search.id()].context.reset();
  if (finished) {
    finished_.insert(search.id());
    SPDLOG_INFO("search {}: its {} events are read", search.id(), after);
    return true;
  }
  if (stopping_) return true;
  if (status.error_code() == grpc::StatusCode::NOT_FOUND) {
    SPDLOG_WARN("search {}: seekd no longer has it ({})", search.id(), status.error_message());
    return true;
  }
  SPDLOG_WARN("search {}: watching ended ({}: {}); resuming after event {}", search.id(),
              static_cast<int>(status.error_code()), status.error_message(), after);
  return false;
}

void Exporter::Push(EventRow row) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return stopping_ || queue_.size() < options_.queue; });
  queue_.push_back(std::move(row));
  changed_.notify_all();
}

// Commits the queue's rows in order, a batch at a time; a failed batch is tried again, with a
// growing wait, until PostgreSQL takes it. At a stop, what is queued gets one more try.
void Exporter::WriteLoop() {
  double wait = options_.retry_s;
  bool failing = false;
  for (;;) {
    std::vector<EventRow> batch;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      const auto n = std::min(queue_.size(), options_.batch);
      batch.assign(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
    }
    try {
      postgres_.Write(batch);
    } catch (const ExportError& e) {
      SPDLOG_ERROR("{}; {} events wait, trying again in {:g} s", e.what(), batch.size(), wait);
      failing = true;
      if (WaitOrStop(wait)) return;  // what is not committed is read from seekd next time
      wait = Backoff(wait);
      continue;
    }
    if (failing) SPDLOG_INFO("PostgreSQL takes events again");
    failing = false;
    wait = options_.retry_s;
    std::scoped_lock lock(mutex_);
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(batch.size()));
    changed_.notify_all();
  }
}

}  // namespace seekd::exporter
