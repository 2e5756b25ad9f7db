// CSV output: round-trip doubles ('.' decimal, shortest form that parses back
// exactly, std::to_chars: no locale), a header row with units in the names.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

namespace handsim {

/// Shortest decimal text that reads back to exactly `v` ("nan", "inf" for non-finite).
std::string formatDouble(double v);

/// One CSV field as RFC 4180 writes it: quoted (with `"` doubled) when it holds a comma,
/// a quote, a CR or an LF; as is otherwise.
std::string csvField(const std::string& text);

/// Streams rows to a file. The file is written as `<path>.partial` and renamed
/// to `path` by finish(); abandon() keeps it under `<stem>.partial.csv` so a
/// half-written file is never mistaken for a finished one. A failed write
/// (full disk) throws OutputError; the writer then only abandons.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one row; must have as many values as the header. Throws
  /// std::runtime_error (wrong count) or OutputError (a failed write).
  void row(const std::vector<double>& values);
  /// Flushes, fsyncs and renames to the final path. Returns it. Throws OutputError
  /// (the file is then kept as `<stem>.partial.csv`, as by abandon()).
  std::string finish();
  /// Flushes (unless a write failed) and keeps the file as `<stem>.partial.csv`.
  /// Returns that path (or the final one if finish() succeeded). Does not throw.
  std::string abandon();
  /// The name abandon() keeps the file under.
  std::string partialPath() const;
  size_t rows() const { return rows_; }
  size_t columns() const { return columns_; }

 private:
  // Writes out buf_ (throws OutputError, and the writer is then failed_).
  void flush();
  std::string path_, tmp_;
  int fd_ = -1;
  bool failed_ = false;  ///< a write failed: no more writes
  std::string kept_;     ///< where the file ended (final or partial name), "" while open
  size_t columns_ = 0, rows_ = 0;
  std::string line_, buf_;
};

/// A small CSV table held in memory (a kind's extra file: grasp.csv, contacts.csv ...).
struct CsvTable {
  std::vector<std::string> header;
  std::string body;                 ///< rows as text (round-trip decimals)
  /// Appends a row of numbers (formatDouble). Throws std::runtime_error on a wrong count.
  void row(const std::vector<double>& values);
  /// Appends a row of fields (quoted where needed).
  void rowText(const std::vector<std::string>& fields);
  std::string text() const;
};

}  // namespace handsim
