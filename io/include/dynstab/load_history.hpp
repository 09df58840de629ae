// The load history file (forces.csv) the solver writes and post-processing reads.
//
// One row per time step (step 0 is the initial state, t = k·Δt), comma separated, with a
// header line. Columns, in this order:
//   step, time, alpha_deg, phi_deg, p_star, q_star, r_star,
//   CA, CY, CN, Cl, Cm, Cn,                    (total, body axes about the CG)
//   then for each wall patch <family> in mesh order:
//   <family>.CA, <family>.CY, <family>.CN, <family>.Cl, <family>.Cm, <family>.Cn
// time is non-dimensional, t·c∞/D, non-decreasing (0 on every row of a steady history
// converged with local time steps, which has no physical time) (the solver's unit: ρ∞ = 1, c∞ = 1, lengths in D);
// alpha_deg and phi_deg are the body's attitude (angle of attack, roll angle) at that
// step; p_star, q_star, r_star the rates made non-dimensional with D/(2V) (paper
// Eqs. 3.11, 3.15). Coefficients: reference area πD²/4, length D, conventions in README.
// Numbers: the step as an integer, every other value as printf's %.12g, so that a file
// read and written again is the same text.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dynstab::loads {

inline constexpr const char* history_file = "forces.csv";

inline constexpr std::array<std::string_view, 7> kinematic_columns = {
    "step", "time", "alpha_deg", "phi_deg", "p_star", "q_star", "r_star"};
inline constexpr std::array<std::string_view, 6> coefficient_names = {"CA", "CY", "CN",
                                                                      "Cl", "Cm", "Cn"};

/// "<family>.<coefficient>", e.g. "fin1.Cl".
inline std::string patch_column(std::string_view family, std::string_view coefficient) {
  return std::string(family) + "." + std::string(coefficient);
}

}  // namespace dynstab::loads

namespace dynstab::io {

/// CA, CY, CN, Cl, Cm, Cn of one row, in the order of loads::coefficient_names.
using LoadCoefficients = std::array<double, loads::coefficient_names.size()>;

/// One time step of a load history, as a run records it.
struct LoadRow {
  long step = 0;
  double time = 0.0, alpha_deg = 0.0, phi_deg = 0.0, p_star = 0.0, q_star = 0.0, r_star = 0.0;
  LoadCoefficients total{};
  std::vector<LoadCoefficients> patches;  // one per wall family, in column order
};

/// A forces.csv in memory: named columns of equal length, one value per saved time step
/// (the step too, as a double: it is a whole number).
struct LoadHistory {
  std::string source;                       // file it came from ("" when built in memory)
  std::vector<std::string> names;           // column names, in file order
  std::vector<std::vector<double>> values;  // values[column][row]
  std::vector<std::string> components;      // groups of patch columns added after reading (not patches)

  std::size_t n_rows() const { return values.empty() ? 0 : values.front().size(); }
  bool has(std::string_view name) const;
  /// The column called `name`; throws InputError naming the column and the file.
  const std::vector<double>& column(std::string_view name) const;
  std::vector<double>& column(std::string_view name);
  /// Appends a column (throws InputError if the name exists or the length differs).
  std::vector<double>& add_column(std::string name, std::vector<double> data);
  /// Wall-patch families in file order, from the "<family>.CA" columns (not components).
  std::vector<std::string> families() const;

  /// Appends a row to a history of the contract's columns (make_load_history), without
  /// components; throws InputError when the row's patch count is not the families'.
  void append(const LoadRow& row);
  /// Keeps only the rows with step ≤ last_step (a restart continues from there).
  void keep_steps_through(long last_step);
  /// Removes every row, keeping the columns (for a writer that streams its rows).
  void clear_rows();
};

/// A history with the contract's columns for the given wall families, `n_rows` rows of
/// zeros (0 for one that records a run row by row).
LoadHistory make_load_history(const std::vector<std::string>& families, std::size_t n_rows);

/// Parses forces.csv text. Checks the header against the contract (kinematic and total
/// columns first, in order, then complete groups of 6 per patch), that every row has every
/// field as a finite number and that time never decreases. Errors (InputError) read
/// "<source>:<line>: column <n> (<name>): ...".
LoadHistory parse_load_history(std::string_view text, std::string source);
/// Reads and parses a forces.csv; IoError if it cannot be read.
LoadHistory read_load_history(const std::filesystem::path& path);

/// The header line of forces.csv text, with its newline.
std::string format_load_history_header(const LoadHistory& history);
/// The lines of rows [first_row, n_rows): the step as an integer, the rest as %.12g.
/// Throws InputError for a step that is not a whole number.
std::string format_load_history_rows(const LoadHistory& history, std::size_t first_row = 0);
/// forces.csv text: the header and every row.
std::string format_load_history(const LoadHistory& history);
/// Writes the history atomically.
void write_load_history(const std::filesystem::path& path, const LoadHistory& history);

}  // namespace dynstab::io
