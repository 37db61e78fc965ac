#pragma once
// Result files that stay readable whatever ends the process (docs/sil.md, "Outputs when a run
// ends early"): text files written in whole lines and JSON files replaced atomically.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace dct::sil {

// A text file written in whole lines. Lines collect in a buffer that reaches the file by
// write(2) only at a line boundary, so a process killed at any moment (kill -9) leaves a file
// that ends on a whole line: it loses at most the buffered lines, never half of one. stdio's
// FILE buffer flushes wherever it fills, i.e. mid-line.
class LineFile {
 public:
  LineFile() = default;
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;
  ~LineFile();

  // Creates (truncates) path. False + error() when it cannot.
  [[nodiscard]] bool Open(const std::string& path);
  // One or more whole lines, each ending in '\n'.
  void Append(std::string_view lines);
  // Writes the buffer out; false + error() on a write error (kept until Close).
  bool Flush();
  [[nodiscard]] bool Close();  // false when any write failed
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  int fd_ = -1;
  std::string path_;
  std::string buffer_;
  std::string error_;
};

// Cuts a text file after its last '\n' (a writer killed inside write(2) can leave a short
// write). Returns the bytes removed; 0 when the file is missing or already ends on a line.
std::uintmax_t TrimToWholeLines(const std::string& path);

// Writes text to path through PATH.tmp + rename(2): a reader (or a crash) sees the old file or
// the new one, never part of it. False + error on failure (the temporary file is removed).
[[nodiscard]] bool WriteFileAtomically(const std::string& path, std::string_view text,
                                       std::string& error);

}  // namespace dct::sil
