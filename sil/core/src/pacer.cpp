#include "dct/sil/pacer.hpp"

#include <algorithm>
#include <cerrno>
#include <limits>

namespace dct::sil {
namespace {

constexpr std::uint64_t kNsPerS = 1'000'000'000;
constexpr double kNsPerUs = 1000.0;
constexpr std::size_t kReserveSamples = 1U << 16;
constexpr std::size_t kKeptStalls = 64;  // metrics.json lists the first ones, counts them all
// Upper bounds of the wake-up lateness bins, us: a bare 1 kHz loop on a quiet virtual machine
// wakes late by median 40-90 us and p99 0.3-0.8 ms, with stalls of several ms.
constexpr std::uint32_t kHistogramUpper_us[] = {50, 100, 200, 500, 1000, 2000, 5000, 10000};

timespec ToTimespec(std::uint64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

std::uint32_t Clamp32(std::uint64_t v) {
  return static_cast<std::uint32_t>(
      std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

nlohmann::json Summary(std::vector<std::uint32_t> v) {
  nlohmann::json j;
  if (v.empty()) {
    j["median"] = nullptr;
    j["p99"] = nullptr;
    j["max"] = nullptr;
    return j;
  }
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const std::size_t i =
        std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
    return static_cast<double>(v[i]) / kNsPerUs;
  };
  j["median"] = at(0.5);
  j["p99"] = at(0.99);
  j["max"] = static_cast<double>(v.back()) / kNsPerUs;
  return j;
}

}  // namespace

Pacer::Pacer(std::uint64_t period_ns) : period_ns_(period_ns) {
  late_ns_.reserve(kReserveSamples);
  work_ns_.reserve(kReserveSamples);
}

std::uint64_t Pacer::MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerS + static_cast<std::uint64_t>(ts.tv_nsec);
}

void Pacer::Start() {
  start_ns_ = MonotonicNs();
  period_begin_ns_ = start_ns_;
  deadline_ns_ = start_ns_ + period_ns_;
  periods_ = overruns_ = skipped_ = 0;
  late_ns_.clear();
  work_ns_.clear();
  stalls_.clear();
  stall_count_ = stall_total_ns_ = 0;
}

std::uint64_t Pacer::ElapsedNs() const {
  return MonotonicNs() - start_ns_;
}

void Pacer::WaitNext() {
  const std::uint64_t work_end = MonotonicNs();
  work_ns_.push_back(Clamp32(work_end - period_begin_ns_));
  ++periods_;
  if (work_end > deadline_ns_) {
    ++overruns_;
    // Skip the deadlines already missed; keep the phase of the original schedule.
    const std::uint64_t missed = (work_end - deadline_ns_) / period_ns_;
    skipped_ += missed;
    deadline_ns_ += missed * period_ns_;
  }
  const timespec ts = ToTimespec(deadline_ns_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const std::uint64_t woke = MonotonicNs();
  const std::uint32_t late = Clamp32(woke > deadline_ns_ ? woke - deadline_ns_ : 0);
  late_ns_.push_back(late);
  if (late >= period_ns_) {
    ++stall_count_;
    stall_total_ns_ += late;
    if (stalls_.size() < kKeptStalls) stalls_.push_back({deadline_ns_ - start_ns_, late});
  }
  period_begin_ns_ = woke;
  deadline_ns_ += period_ns_;
}

nlohmann::json Pacer::Report() const {
  nlohmann::json j;
  j["period_us"] = static_cast<double>(period_ns_) / kNsPerUs;
  j["periods"] = periods_;
  j["overruns"] = overruns_;
  j["skipped_periods"] = skipped_;
  j["wakeup_late_us"] = Summary(late_ns_);
  constexpr std::size_t kBins = sizeof(kHistogramUpper_us) / sizeof(kHistogramUpper_us[0]) + 1;
  std::vector<std::uint64_t> count(kBins, 0);
  for (const std::uint32_t late : late_ns_) {
    std::size_t b = 0;
    while (b + 1 < kBins && static_cast<double>(late) / kNsPerUs >= kHistogramUpper_us[b]) ++b;
    ++count[b];
  }
  j["wakeup_late_histogram"] = {{"upper_us", kHistogramUpper_us}, {"count", count}};
  j["work_us"] = Summary(work_ns_);
  nlohmann::json first = nlohmann::json::array();
  for (const Stall& st : stalls_) {
    first.push_back({{"at_s", static_cast<double>(st.at_ns) / static_cast<double>(kNsPerS)},
                     {"late_ms", static_cast<double>(st.late_ns) / (kNsPerUs * kNsPerUs)}});
  }
  j["stalls"] = {{"count", stall_count_},
                 {"total_ms", static_cast<double>(stall_total_ns_) / (kNsPerUs * kNsPerUs)},
                 {"first", first}};
  return j;
}

}  // namespace dct::sil
