#pragma once
// What watches a run: every frame in bus order, every tick's trace row, progress, and the end
// of the run with its metrics. The plant loops (lockstep, direct, real time) call them; the
// result files (trace.csv, bus.log, metrics.json) and the progress bar are observers, so the
// plant core itself writes no file and a test can watch a launch without any.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dct/hal/can_frame.hpp"
#include "dct/sil/bus_log.hpp"
#include "dct/sil/progress.hpp"
#include "dct/sil/trace.hpp"

namespace dct::sil {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // A frame of either direction, in bus order, stamped (simulated time in lockstep).
  virtual void OnFrame(const hal::CanFrame& frame, std::uint64_t stamp_us) {
    (void)frame;
    (void)stamp_us;
  }
  // The tick's trace row (plant state at the tick, commands applied during it).
  virtual void OnRow(const TraceRow& row) { (void)row; }
  // About every 100 simulated ms, and once at the end.
  virtual void OnProgress(double simulated_s, double duration_s) {
    (void)simulated_s;
    (void)duration_s;
  }
  // End of the run with its metrics (metrics.json's content). False + error on failure.
  virtual bool OnFinish(const nlohmann::json& metrics, std::string& error) {
    (void)metrics;
    (void)error;
    return true;
  }
};

using Observers = std::vector<RunObserver*>;  // not owned

// Keeps every trace row in memory (the bench's result, metrics).
class RowCollector final : public RunObserver {
 public:
  void OnRow(const TraceRow& row) override { rows_.push_back(row); }
  [[nodiscard]] const std::vector<TraceRow>& rows() const { return rows_; }
  [[nodiscard]] std::vector<TraceRow> Take() { return std::move(rows_); }

 private:
  std::vector<TraceRow> rows_;
};

// trace.csv.
class TraceFile final : public RunObserver {
 public:
  [[nodiscard]] bool Open(const std::string& path, std::string& error);
  void OnRow(const TraceRow& row) override { writer_.Write(row); }
  bool OnFinish(const nlohmann::json& metrics, std::string& error) override;

 private:
  TraceWriter writer_;
};

// bus.log (candump -l); channel is its IFACE column.
class BusLogFile final : public RunObserver {
 public:
  [[nodiscard]] bool Open(const std::string& path, const std::string& channel, std::string& error);
  void OnFrame(const hal::CanFrame& frame, std::uint64_t stamp_us) override {
    log_.Write(frame, stamp_us);
  }
  bool OnFinish(const nlohmann::json& metrics, std::string& error) override;

 private:
  BusLog log_;
};

// metrics.json, written at the end, atomically (temp file + rename).
class MetricsFile final : public RunObserver {
 public:
  explicit MetricsFile(std::string path) : path_(std::move(path)) {}
  bool OnFinish(const nlohmann::json& metrics, std::string& error) override;

 private:
  std::string path_;
};

// The progress bar on stderr (ProgressPrinter).
class ProgressBar final : public RunObserver {
 public:
  ProgressBar(std::string label, bool enabled) : printer_(std::move(label), enabled) {}
  void OnProgress(double simulated_s, double duration_s) override {
    printer_.Update(simulated_s, duration_s);
  }
  bool OnFinish(const nlohmann::json& metrics, std::string& error) override;

 private:
  ProgressPrinter printer_;
};

// The three result files of a run in one folder (created if missing).
class ResultFiles {
 public:
  [[nodiscard]] bool Open(const std::string& dir, const std::string& bus_log_channel,
                          std::string& error);
  [[nodiscard]] Observers observers() { return {&trace_, &bus_log_, metrics_.get()}; }

 private:
  TraceFile trace_;
  BusLogFile bus_log_;
  std::unique_ptr<MetricsFile> metrics_;
};

// Calls OnFinish on every observer; false + every observer's error ("; " between) when one
// failed (a full disk fails trace.csv, bus.log and metrics.json alike).
[[nodiscard]] bool FinishObservers(const Observers& observers, const nlohmann::json& metrics,
                                   std::string& error);

}  // namespace dct::sil
