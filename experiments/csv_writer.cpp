#include "experiments/csv_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "experiments/atomic_file.h"

namespace handsim {

std::string formatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Bytes buffered before a write(2): large enough that syscalls do not matter.
constexpr size_t kCsvBufferBytes = 1 << 16;

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), tmp_(path + ".partial"), columns_(header.size()) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path_, "open", errno);
  for (size_t i = 0; i < header.size(); ++i) buf_ += (i ? "," : "") + csvField(header[i]);
  buf_ += "\n";
}

CsvWriter::~CsvWriter() {
  if (kept_.empty()) abandon();
}

void CsvWriter::flush() {
  if (failed_ || buf_.empty()) return;
  try {
    writeAll(fd_, buf_.data(), buf_.size(), path_);
  } catch (const OutputError&) {
    failed_ = true;
    buf_.clear();
    throw;
  }
  buf_.clear();
}

std::string CsvWriter::partialPath() const {
  const std::filesystem::path p(path_);
  return (p.parent_path() / (p.stem().string() + ".partial.csv")).string();
}

void CsvWriter::row(const std::vector<double>& values) {
  if (!kept_.empty()) throw std::runtime_error(path_ + ": row() after finish()");
  if (failed_) throw std::runtime_error(path_ + ": row() after a failed write");
  if (values.size() != columns_)
    throw std::runtime_error(path_ + ": row has " + std::to_string(values.size()) + " values, header has " +
                             std::to_string(columns_));
  line_.clear();
  char buf[64];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line_ += ',';
    const double v = values[i];
    if (std::isfinite(v)) {
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      line_.append(buf, r.ptr);
    } else {
      line_ += formatDouble(v);
    }
  }
  line_ += '\n';
  buf_ += line_;
  ++rows_;
  if (buf_.size() >= kCsvBufferBytes) flush();
}

std::string CsvWriter::finish() {
  if (!kept_.empty()) throw std::runtime_error(path_ + ": finish() after finish() or abandon()");
  if (failed_) throw std::runtime_error(path_ + ": finish() after a failed write");
  try {
    flush();
    if (::fsync(fd_) != 0 && errno != EINVAL) throw OutputError(path_, "fsync", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw OutputError(path_, "close", errno);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) throw OutputError(path_, "rename", errno);
    kept_ = path_;
  } catch (const OutputError&) {
    failed_ = true;
    abandon();
    throw;
  }
  return path_;
}

std::string CsvWriter::abandon() {
  if (!kept_.empty()) return kept_;
  // what was written stays readable under the partial name; nothing is left under a temp name
  if (fd_ >= 0) {
    try {
      flush();
    } catch (const OutputError&) {
    }
    ::close(fd_);
    fd_ = -1;
  }
  kept_ = partialPath();
  if (::rename(tmp_.c_str(), kept_.c_str()) != 0) ::unlink(tmp_.c_str());
  return kept_;
}

void CsvTable::row(const std::vector<double>& values) {
  if (values.size() != header.size())
    throw std::runtime_error("csv table: row has " + std::to_string(values.size()) + " values, header " +
                             std::to_string(header.size()));
  for (size_t i = 0; i < values.size(); ++i) body += (i ? "," : "") + formatDouble(values[i]);
  body += "\n";
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void CsvTable::rowText(const std::vector<std::string>& fields) {
  for (size_t i = 0; i < fields.size(); ++i) body += (i ? "," : "") + csvField(fields[i]);
  body += "\n";
}

std::string CsvTable::text() const {
  std::string h;
  for (size_t i = 0; i < header.size(); ++i) h += (i ? "," : "") + csvField(header[i]);
  return h + "\n" + body;
}

}  // namespace handsim
