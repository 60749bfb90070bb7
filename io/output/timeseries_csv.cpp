// CSV copy of the time series: header with units, 17 significant digits per value.
#include "io/output/timeseries_csv.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace geospar::io {
namespace {

// RFC 4180 quoting: a field holding a comma, quote or line break is quoted, quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace

void TimeseriesCsv::check(bool ok, const char* what) const {
  if (!ok) {
    throw std::runtime_error("time-series CSV " + path_ + ": " + what + " failed: " + std::strerror(errno));
  }
}

void TimeseriesCsv::open(const std::string& path, const std::vector<std::string>& names,
                         const std::vector<std::string>& units) {
  path_ = path;
  file_.reset(std::fopen(path.c_str(), "w"));
  check(file_ != nullptr, "fopen");
  std::string header;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c > 0) header += ',';
    header += csv_field(units[c].empty() ? names[c] : names[c] + "[" + units[c] + "]");
  }
  header += '\n';
  check(std::fputs(header.c_str(), file_.get()) >= 0, "writing the header");
  check(std::fflush(file_.get()) == 0, "fflush");
}

void TimeseriesCsv::append(const std::vector<std::vector<double>>& columns, std::size_t rows) {
  if (!file_) return;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      check(std::fprintf(file_.get(), c == 0 ? "%.17g" : ",%.17g", columns[c][r]) >= 0, "writing a row");
    }
    check(std::fputc('\n', file_.get()) != EOF, "writing a row");
  }
  check(std::fflush(file_.get()) == 0, "fflush");
}

void TimeseriesCsv::close() {
  if (!file_) return;
  std::FILE* file = file_.release();
  check(std::fclose(file) == 0, "fclose");
}

}  // namespace geospar::io
