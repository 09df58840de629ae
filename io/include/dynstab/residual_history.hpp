// The convergence history of a steady or pseudo-time solve: one row per iteration with the
// L2 norm of each equation's residual (absolute, in the solver's nondimensional units; a
// plot normalises it, e.g. by its largest value over the first five iterations, since at
// α = 0 the first y and z momentum residuals are round-off), the Courant number and the
// largest change of a load coefficient over the convergence window. Written as residuals.csv
// beside forces.csv and as the ConvergenceHistory_t of solution.cgns (solution_cgns.hpp).
//
// residuals.csv: a header line, then one row per iteration:
//   iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change
// the iteration as an integer, every other value as the shortest text of 10 significant
// digits (std::to_chars general). A value the run does not have (the load change before its
// window is full) is an empty field, never 0.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dynstab::io {

inline constexpr const char* residual_history_file = "residuals.csv";

struct ResidualRow {
  long iteration = 0;
  std::array<std::optional<double>, 5> residual;  // L2 norms
  std::optional<double> cfl;
  std::optional<double> load_change;  // empty until a full window exists
};

struct ResidualHistory {
  std::vector<ResidualRow> rows;

  void append(const ResidualRow& row) { rows.push_back(row); }
  /// Drops the rows after `iteration` (a resumed run continues from its checkpoint).
  void truncate_after(long iteration);
};

/// residuals.csv text: the header and every row.
std::string format_residual_history(const ResidualHistory& history);
/// Parses residuals.csv text (blank lines skipped). Throws IoError reading
/// "<source>: row <line>, column <n>: ..." for a field that is not a finite number, or
/// naming the header or the field count.
ResidualHistory parse_residual_history(std::string_view text, const std::string& source);
/// Reads and parses a residuals.csv; IoError if it cannot be read.
ResidualHistory read_residual_history(const std::filesystem::path& path);
/// Writes residuals.csv atomically (temporary file, then rename). Throws IoError.
void write_residual_history(const std::filesystem::path& path, const ResidualHistory& history);

}  // namespace dynstab::io
