#pragma once
// Time as seekd's modules see it: injected, so that the simulator runs on a virtual clock and a
// ten-minute search takes milliseconds in a test.

#include <atomic>
#include <chrono>
#include <memory>

namespace seekd {

class Clock {
 public:
  using Ptr = std::shared_ptr<Clock>;
  virtual ~Clock() = default;
  // Seconds since an arbitrary epoch fixed for the clock's lifetime.
  virtual double NowS() const = 0;
};

// Wall time (steady).
class SteadyClock final : public Clock {
 public:
  double NowS() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

// The calendar: Unix seconds (what the memory of objects is dated by).
class SystemClock final : public Clock {
 public:
  double NowS() const override {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
};

// Time that moves only when told to; safe to read from any thread.
class VirtualClock final : public Clock {
 public:
  double NowS() const override { return now_s_.load(); }
  // Advances by dt seconds (ignored when negative).
  void Advance(double dt_s) {
    if (dt_s <= 0) return;
    double current = now_s_.load();
    while (!now_s_.compare_exchange_weak(current, current + dt_s)) {
    }
  }

 private:
  std::atomic<double> now_s_{0.0};
};

}  // namespace seekd
