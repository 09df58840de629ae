// residuals.csv: writing and strict reading (dynstab/residual_history.hpp).
#include "dynstab/residual_history.hpp"

#include <charconv>
#include <cmath>

#include "csv.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::io {
namespace {

constexpr std::string_view header = "iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change";
constexpr std::size_t n_columns = 8;

void put(std::string& line, const std::optional<double>& v) {
  line += ',';
  if (!v || !std::isfinite(*v)) return;  // unknown: empty, never 0 (nor inf/nan text)
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, *v, std::chars_format::general, 10);
  line.append(b, r.ptr);
}

}  // namespace

void ResidualHistory::truncate_after(long iteration) {
  while (!rows.empty() && rows.back().iteration > iteration) rows.pop_back();
}

std::string format_residual_history(const ResidualHistory& history) {
  std::string text = std::string(header) + "\n";
  for (const ResidualRow& r : history.rows) {
    std::string line = std::to_string(r.iteration);
    for (const auto& v : r.residual) put(line, v);
    put(line, r.cfl);
    put(line, r.load_change);
    text += line + "\n";
  }
  return text;
}

ResidualHistory parse_residual_history(std::string_view text, const std::string& source) {
  csv::Lines lines(text);
  std::string_view line;
  if (!lines.next(line) || csv::trim(line) != header)
    throw IoError(source + ": header is not \"" + std::string(header) + "\"");
  ResidualHistory h;
  while (lines.next(line)) {
    if (csv::trim(line).empty()) continue;
    const std::string row = std::to_string(lines.number());
    const auto f = csv::split(line);
    if (f.size() != n_columns)
      throw IoError(source + ": row " + row + " has " + std::to_string(f.size()) + " fields, not " +
                    std::to_string(n_columns));
    // An empty field is a value the run does not have; anything else must be a number.
    const auto number = [&](std::size_t column) -> std::optional<double> {
      if (f[column].empty()) return std::nullopt;
      const std::optional<double> v = csv::finite_number(f[column]);
      if (!v)
        throw IoError(source + ": row " + row + ", column " + std::to_string(column + 1) + ": '" +
                      std::string(f[column]) + "' is not a finite number");
      return v;
    };
    ResidualRow r;
    const auto iteration = number(0);
    if (!iteration) throw IoError(source + ": row " + row + " has no iteration");
    r.iteration = static_cast<long>(*iteration);
    for (std::size_t k = 0; k < r.residual.size(); ++k) r.residual[k] = number(k + 1);
    r.cfl = number(6);
    r.load_change = number(7);
    h.rows.push_back(r);
  }
  return h;
}

ResidualHistory read_residual_history(const std::filesystem::path& path) {
  return parse_residual_history(read_file(path), path.string());
}

void write_residual_history(const std::filesystem::path& path, const ResidualHistory& history) {
  write_file_atomic(path, format_residual_history(history));
}

}  // namespace dynstab::io
