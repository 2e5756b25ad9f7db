#include "experiments/csv_writer.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace handsim {

std::string formatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), tmp_(path + ".partial"), columns_(header.size()) {
  f_ = std::fopen(tmp_.c_str(), "w");
  if (!f_) throw std::runtime_error(tmp_ + ": cannot open for writing");
  std::string h;
  for (size_t i = 0; i < header.size(); ++i) h += (i ? "," : "") + header[i];
  h += "\n";
  std::fwrite(h.data(), 1, h.size(), f_);
}

CsvWriter::~CsvWriter() {
  if (f_) abandon();
}

void CsvWriter::row(const std::vector<double>& values) {
  if (!f_) throw std::runtime_error(path_ + ": row() after finish()");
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
  std::fwrite(line_.data(), 1, line_.size(), f_);
  ++rows_;
}

std::string CsvWriter::finish() {
  std::fflush(f_);
  fsync(fileno(f_));
  std::fclose(f_);
  f_ = nullptr;
  std::filesystem::rename(tmp_, path_);
  return path_;
}

std::string CsvWriter::abandon() {
  std::fflush(f_);
  std::fclose(f_);
  f_ = nullptr;
  std::filesystem::path p(path_);
  const std::string kept = (p.parent_path() / (p.stem().string() + ".partial.csv")).string();
  std::filesystem::rename(tmp_, kept);
  return kept;
}

void CsvTable::row(const std::vector<double>& values) {
  if (values.size() != header.size())
    throw std::runtime_error("csv table: row has " + std::to_string(values.size()) + " values, header " +
                             std::to_string(header.size()));
  for (size_t i = 0; i < values.size(); ++i) body += (i ? "," : "") + formatDouble(values[i]);
  body += "\n";
}

void CsvTable::rowText(const std::vector<std::string>& fields) {
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string& f = fields[i];
    std::string q = f;
    if (f.find_first_of(",\"\n") != std::string::npos) {
      q = "\"";
      for (char c : f) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      q += "\"";
    }
    body += (i ? "," : "") + q;
  }
  body += "\n";
}

std::string CsvTable::text() const {
  std::string h;
  for (size_t i = 0; i < header.size(); ++i) h += (i ? "," : "") + header[i];
  return h + "\n" + body;
}

}  // namespace handsim
