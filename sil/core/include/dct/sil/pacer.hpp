#pragma once
// Real-time pacing: a fixed period on CLOCK_MONOTONIC with absolute sleeps
// (clock_nanosleep(TIMER_ABSTIME)), so lateness in one period never accumulates into the
// next. Measures how late each wake-up was (period jitter) and counts overruns: periods whose
// work ended after the next deadline. A wake-up a whole period late or more is a bench stall
// (the host did not run the loop), kept with its time and length. Used only in --realtime
// runs, never in lockstep.

#include <cstdint>
#include <ctime>
#include <vector>

#include <nlohmann/json.hpp>

namespace dct::sil {

class Pacer {
 public:
  explicit Pacer(std::uint64_t period_ns);

  // Sets the first deadline one period from now and resets the statistics.
  void Start();
  // Records the end of this period's work, sleeps until the next deadline and records the
  // wake-up lateness. When the work overran, the schedule skips the missed deadlines.
  void WaitNext();
  // Nanoseconds of CLOCK_MONOTONIC since Start().
  [[nodiscard]] std::uint64_t ElapsedNs() const;

  [[nodiscard]] std::uint64_t periods() const { return periods_; }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint64_t skipped_periods() const { return skipped_; }
  // How late the last wake-up was (0 before the first).
  [[nodiscard]] std::uint64_t last_late_ns() const {
    return late_ns_.empty() ? 0 : late_ns_.back();
  }
  // {"period_us", "periods", "overruns", "skipped_periods", "wakeup_late_us": {median, p99,
  //  max}, "wakeup_late_histogram": {"upper_us": [...], "count": [...]} (the last bin has no
  //  upper bound), "work_us": {median, p99, max}, "stalls": {"count", "total_ms", "first":
  //  [{"at_s", "late_ms"}...]}}
  [[nodiscard]] nlohmann::json Report() const;

  [[nodiscard]] static std::uint64_t MonotonicNs();

 private:
  std::uint64_t period_ns_;
  std::uint64_t start_ns_ = 0;
  std::uint64_t deadline_ns_ = 0;
  std::uint64_t period_begin_ns_ = 0;
  std::uint64_t periods_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
  std::vector<std::uint32_t> late_ns_;  // per wake-up
  std::vector<std::uint32_t> work_ns_;  // per period
  struct Stall {
    std::uint64_t at_ns;    // the deadline missed, since Start()
    std::uint32_t late_ns;  // how late the wake-up came
  };
  std::vector<Stall> stalls_;  // the first kKeptStalls
  std::uint64_t stall_count_ = 0;
  std::uint64_t stall_total_ns_ = 0;
};

}  // namespace dct::sil
