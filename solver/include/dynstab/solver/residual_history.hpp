// The convergence history of a steady or pseudo-time solve: one row per iteration with the
// L2 norm of each equation's residual (absolute, in the solver's nondimensional units; a
// plot normalises it, e.g. by its largest value over the first five iterations, since at
// α = 0 the first y and z momentum residuals are round-off), the Courant number and the
// largest change of a load coefficient over the convergence window. Written as residuals.csv
// beside forces.csv and as the ConvergenceHistory_t of solution.cgns.
//
// residuals.csv: a header line, then one row per iteration:
//   iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change
// A value the run does not have (the load change before its window is full) is an empty
// field, never 0.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dynstab::solver {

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
  /// Writes residuals.csv atomically (temporary file, then rename). Throws IoError.
  void write_csv(const std::filesystem::path& path) const;
  /// Reads a file written by write_csv. Throws IoError naming the file and row.
  static ResidualHistory read_csv(const std::filesystem::path& path);
};

}  // namespace dynstab::solver
