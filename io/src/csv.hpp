// Comma-separated text as the io library's CSV files use it (forces.csv, residuals.csv):
// lines, fields and strict numbers, shared so that every reader accepts the same text.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>
#include <system_error>
#include <vector>

namespace dynstab::io::csv {

/// `s` without the blanks around it (and a '\r' of a CRLF line end).
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// The fields of one line, each trimmed; an empty field stays (as "").
inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// The whole field as a finite number; none for anything else (empty, trailing text, inf,
/// nan), so that a reader names the field in its own words.
inline std::optional<double> finite_number(std::string_view field) {
  double v = 0.0;
  const char* b = field.data();
  const char* e = b + field.size();
  const auto r = std::from_chars(b, e, v);
  if (field.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The lines of a text one after the other, numbered from 1 (a last line without its
/// newline counts; the empty rest after a final newline does not).
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    line = text_.substr(pos_, nl == std::string_view::npos ? text_.npos : nl - pos_);
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    ++number_;
    return true;
  }
  /// The number of the line next() returned last (0 before the first).
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

}  // namespace dynstab::io::csv
