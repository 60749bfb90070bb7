// CSV copy of the time series, written by one rank: a `name[unit]` header, one line per row.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace geospar::io {

class TimeseriesCsv {
 public:
  // Creates (truncates) `path` and writes the header line `name[unit],...` (a column with an
  // empty unit is headed by its name alone). Throws std::runtime_error on I/O failure.
  void open(const std::string& path, const std::vector<std::string>& names, const std::vector<std::string>& units);
  // Appends `rows` lines; columns[c][r] is column c of row r, printed with 17 significant
  // digits (round-trips a double). Flushes, so the file is complete up to here.
  // Throws std::runtime_error on I/O failure.
  void append(const std::vector<std::vector<double>>& columns, std::size_t rows);
  // Closes; throws std::runtime_error on failure. Nothing happens if the file is not open.
  void close();
  // Drops the file without reporting errors (after a failure has been recorded elsewhere).
  void abandon() { file_.reset(); }
  bool is_open() const { return file_ != nullptr; }

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  void check(bool ok, const char* what) const;

  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string path_;
};

}  // namespace geospar::io
