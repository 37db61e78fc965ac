#include "dct/sil/observer.hpp"

#include <filesystem>
#include <fstream>

#include "dct/sil/crash_safe_file.hpp"

namespace dct::sil {

bool TraceFile::Open(const std::string& path, std::string& error) {
  if (writer_.Open(path)) return true;
  error = writer_.error();
  return false;
}

bool TraceFile::OnFinish(const nlohmann::json& metrics, std::string& error) {
  (void)metrics;
  if (writer_.Close()) return true;
  error = writer_.error();
  return false;
}

bool BusLogFile::Open(const std::string& path, const std::string& channel, std::string& error) {
  if (log_.Open(path, channel)) return true;
  error = log_.error();
  return false;
}

bool BusLogFile::OnFinish(const nlohmann::json& metrics, std::string& error) {
  (void)metrics;
  if (log_.Close()) return true;
  error = log_.error();
  return false;
}

bool MetricsFile::OnFinish(const nlohmann::json& metrics, std::string& error) {
  return WriteFileAtomically(path_, metrics.dump(2) + '\n', error);
}

bool ProgressBar::OnFinish(const nlohmann::json& metrics, std::string& error) {
  (void)error;
  const auto run = metrics.find("run");
  printer_.Done(run == metrics.end() || !run->contains("error"));
  return true;
}

bool ResultFiles::Open(const std::string& dir, const std::string& bus_log_channel,
                       std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create output folder: " + ec.message();
    return false;
  }
  metrics_ = std::make_unique<MetricsFile>(dir + "/metrics.json");
  return trace_.Open(dir + "/trace.csv", error) &&
         bus_log_.Open(dir + "/bus.log", bus_log_channel, error);
}

bool FinishObservers(const Observers& observers, const nlohmann::json& metrics,
                     std::string& error) {
  bool ok = true;
  error.clear();
  for (RunObserver* o : observers) {
    std::string e;
    if (o->OnFinish(metrics, e)) continue;
    error += (ok ? "" : "; ") + e;
    ok = false;
  }
  return ok;
}

}  // namespace dct::sil
