// Load histories (forces.csv): the columns in memory, reading with checked columns, writing
// (dynstab/load_history.hpp).
#include "dynstab/load_history.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "csv.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::io {
namespace {

constexpr std::size_t n_fixed = loads::kinematic_columns.size() + loads::coefficient_names.size();
constexpr std::size_t n_coef = loads::coefficient_names.size();

std::string where(const std::string& source) { return source.empty() ? "" : source + ": "; }

/// Shortest round-trip text, for error messages.
std::string exact_text(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string expected_fixed_column(std::size_t i) {
  if (i < loads::kinematic_columns.size()) return std::string(loads::kinematic_columns[i]);
  return std::string(loads::coefficient_names[i - loads::kinematic_columns.size()]);
}

}  // namespace

bool LoadHistory::has(std::string_view name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<double>& LoadHistory::column(std::string_view name) const {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    throw InputError(where(source) + "no column '" + std::string(name) + "' in the load history");
  }
  return values[static_cast<std::size_t>(it - names.begin())];
}

std::vector<double>& LoadHistory::column(std::string_view name) {
  return const_cast<std::vector<double>&>(std::as_const(*this).column(name));
}

std::vector<double>& LoadHistory::add_column(std::string name, std::vector<double> data) {
  if (has(name)) throw InputError(where(source) + "column '" + name + "' exists already");
  if (!values.empty() && data.size() != n_rows()) {
    throw InputError(where(source) + "column '" + name + "' has " + std::to_string(data.size()) +
                     " rows, the history " + std::to_string(n_rows()));
  }
  names.push_back(std::move(name));
  values.push_back(std::move(data));
  return values.back();
}

std::vector<std::string> LoadHistory::families() const {
  std::vector<std::string> out;
  for (std::size_t i = n_fixed; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n.size() > 3 && n.compare(n.size() - 3, 3, ".CA") == 0) {
      std::string family = n.substr(0, n.size() - 3);
      if (std::find(components.begin(), components.end(), family) == components.end()) {
        out.push_back(std::move(family));
      }
    }
  }
  return out;
}

void LoadHistory::append(const LoadRow& row) {
  // Positional: the contract's column order, as make_load_history lays it out.
  const std::size_t n_patches = names.size() < n_fixed ? 0 : (names.size() - n_fixed) / n_coef;
  if (names.size() < n_fixed || !components.empty() || row.patches.size() != n_patches ||
      names.size() != n_fixed + n_coef * n_patches) {
    throw InputError(where(source) + "load history: " + std::to_string(row.patches.size()) +
                     " wall patches, expected " + std::to_string(n_patches));
  }
  std::size_t c = 0;
  for (double v : {static_cast<double>(row.step), row.time, row.alpha_deg, row.phi_deg, row.p_star, row.q_star,
                   row.r_star})
    values[c++].push_back(v);
  for (double v : row.total) values[c++].push_back(v);
  for (const LoadCoefficients& p : row.patches)
    for (double v : p) values[c++].push_back(v);
}

void LoadHistory::keep_steps_through(long last_step) {
  const std::vector<double> step = column("step");
  for (auto& col : values) {
    std::size_t kept = 0;
    for (std::size_t r = 0; r < step.size(); ++r)
      if (step[r] <= static_cast<double>(last_step)) col[kept++] = col[r];
    col.resize(kept);
  }
}

void LoadHistory::clear_rows() {
  for (auto& col : values) col.clear();
}

LoadHistory make_load_history(const std::vector<std::string>& families, std::size_t n_rows) {
  LoadHistory h;
  for (std::size_t i = 0; i < n_fixed; ++i) h.add_column(expected_fixed_column(i), std::vector<double>(n_rows, 0.0));
  for (const auto& f : families) {
    for (auto c : loads::coefficient_names) h.add_column(loads::patch_column(f, c), std::vector<double>(n_rows, 0.0));
  }
  return h;
}

LoadHistory parse_load_history(std::string_view text, std::string source) {
  LoadHistory h;
  h.source = std::move(source);
  const std::string& src = h.source.empty() ? std::string("load history") : h.source;
  auto fail = [&](std::size_t line, const std::string& what) -> InputError {
    return InputError(src + ":" + std::to_string(line) + ": " + what);
  };

  csv::Lines lines(text);

  // 1. Header: the fixed columns in order, then complete groups of six per patch.
  std::string_view line;
  if (!lines.next(line) || csv::trim(line).empty()) throw fail(1, "empty file, expected the header line");
  const auto header = csv::split(line);
  for (std::size_t i = 0; i < n_fixed; ++i) {
    const std::string want = expected_fixed_column(i);
    if (i >= header.size()) {
      throw fail(1, "header has " + std::to_string(header.size()) + " columns, expected at least " +
                        std::to_string(n_fixed) + " (missing '" + want + "')");
    }
    if (header[i] != want) {
      throw fail(1, "column " + std::to_string(i + 1) + " is '" + std::string(header[i]) + "', expected '" + want +
                        "'");
    }
  }
  if ((header.size() - n_fixed) % n_coef != 0) {
    throw fail(1, "the " + std::to_string(header.size() - n_fixed) + " patch columns are not complete groups of " +
                      std::to_string(n_coef));
  }
  for (std::size_t i = n_fixed; i < header.size(); i += n_coef) {
    const std::string_view first = header[i];
    const std::size_t dot = first.rfind('.');
    if (dot == std::string_view::npos || dot == 0) {
      throw fail(1, "column " + std::to_string(i + 1) + " is '" + std::string(first) + "', expected '<family>.CA'");
    }
    const std::string_view family = first.substr(0, dot);
    for (std::size_t k = 0; k < n_coef; ++k) {
      const std::string want = loads::patch_column(family, loads::coefficient_names[k]);
      if (header[i + k] != want) {
        throw fail(1, "column " + std::to_string(i + k + 1) + " is '" + std::string(header[i + k]) + "', expected '" +
                          want + "'");
      }
    }
  }
  for (auto n : header) {
    if (h.has(n)) throw fail(1, "column '" + std::string(n) + "' appears twice");
    h.names.emplace_back(n);
  }
  h.values.assign(h.names.size(), {});

  // 2. Rows: every field a finite number, time never decreasing.
  const std::size_t time_col = 1;
  while (lines.next(line)) {
    if (csv::trim(line).empty()) continue;
    const std::size_t line_no = lines.number();
    const auto fields = csv::split(line);
    if (fields.size() != h.names.size()) {
      throw fail(line_no,
                 "has " + std::to_string(fields.size()) + " fields, the header " + std::to_string(h.names.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::optional<double> v = csv::finite_number(fields[c]);
      if (!v) {
        throw fail(line_no, "column " + std::to_string(c + 1) + " (" + h.names[c] + "): '" + std::string(fields[c]) +
                                "' is not a finite number");
      }
      h.values[c].push_back(*v);
    }
    const auto& t = h.values[time_col];
    // Non-decreasing: a steady history (local time steps, no physical time) keeps time 0.
    if (t.size() > 1 && !(t.back() >= t[t.size() - 2])) {
      throw fail(line_no, "column 2 (time): " + exact_text(t.back()) + " decreases (previous row " +
                              exact_text(t[t.size() - 2]) + ")");
    }
  }
  if (h.n_rows() == 0) throw fail(lines.number(), "no data rows after the header");
  return h;
}

LoadHistory read_load_history(const std::filesystem::path& path) {
  return parse_load_history(read_file(path), path.string());
}

std::string format_load_history_header(const LoadHistory& history) {
  std::string out;
  for (std::size_t c = 0; c < history.names.size(); ++c) {
    if (c) out += ',';
    out += history.names[c];
  }
  out += '\n';
  return out;
}

std::string format_load_history_rows(const LoadHistory& history, std::size_t first_row) {
  const std::vector<double>& step = history.column("step");
  const auto step_col = static_cast<std::size_t>(&step - history.values.data());
  std::string out;
  char buf[32];
  for (std::size_t r = first_row; r < history.n_rows(); ++r) {
    const double k = step[r];  // a counter, written as an integer
    if (!(std::trunc(k) == k && std::abs(k) < 9e18)) {
      throw InputError(where(history.source) + "row " + std::to_string(r + 1) + ": step " + exact_text(k) +
                       " is not a whole number");
    }
    for (std::size_t c = 0; c < history.names.size(); ++c) {
      if (c) out += ',';
      if (c == step_col) {
        out += std::to_string(static_cast<long>(k));
      } else {
        std::snprintf(buf, sizeof buf, "%.12g", history.values[c][r]);
        out += buf;
      }
    }
    out += '\n';
  }
  return out;
}

std::string format_load_history(const LoadHistory& history) {
  return format_load_history_header(history) + format_load_history_rows(history);
}

void write_load_history(const std::filesystem::path& path, const LoadHistory& history) {
  write_file_atomic(path, format_load_history(history));
}

}  // namespace dynstab::io
