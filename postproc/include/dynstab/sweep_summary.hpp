// The summary of a sweep: every member's derivatives in one tidy table, one figure per
// derivative against the swept variable with the reference data, and the mesh study's
// error bars (the paper's Figures 4.3–4.20 are such figures).
//
// Files written into the sweep's folder:
//   summary.csv / .json    one row per member, quantity and method: the derivatives.csv
//                          columns, one column per swept key, the unit, the error bar, the
//                          nearest reference and the difference from it, the member's cost
//                          and the dynstab version that computed it; a member without
//                          results has empty values (a gap, never a zero)
//   summary.md             the same table for reading, with the cost of each member
//   summary_<quantity>.png the value against the first swept key (with .csv and .gp)
#pragma once

#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "dynstab/postproc.hpp"

namespace dynstab::postproc {

/// The value one member takes for one swept key.
struct SweptValue {
  std::string key;   // dotted name: "flow.mach", "mesh.level", "motion.cprm.rate"
  std::string text;  // as written in the member's name and the table: "1.89"
  double number = std::numeric_limits<double>::quiet_NaN();  // NaN for a string value
};

struct SummaryMember {
  std::string name;                 // the member's folder name
  std::vector<SweptValue> values;   // one per swept key, in the sweep's order
  std::vector<DerivativeRow> rows;  // its derivatives.csv (empty when it has none)
  std::string status = "ok";        // "ok", or why it has no rows ("failed", "missing")
  double wall_s = std::numeric_limits<double>::quiet_NaN();  // every task it used
  double core_s = std::numeric_limits<double>::quiet_NaN();  // wall × threads, summed
  std::string made_by;              // "dynstab 0.1.0 (abc123def456)"
};

struct SweepSummary {
  std::string case_name;
  std::vector<std::string> keys;  // the swept keys, in order
  std::vector<SummaryMember> members;
};

/// One row of summary.csv.
struct SummaryRow {
  std::size_t member = 0;  // index into SweepSummary::members
  DerivativeRow row;       // value NaN: the member has no result for it
  std::string unit;        // unit_of(row.quantity): "1/rad" or "1"
  double error_bar = std::numeric_limits<double>::quiet_NaN();  // ± half-width, same unit
  std::string error_kind;  // "GCI levels 0-1-2 (p 1.93)", "change from level 0", "not asymptotic (...)"
  double reference_value = std::numeric_limits<double>::quiet_NaN();
  std::string reference_source;  // "" when no reference is near enough
  double difference_pct = std::numeric_limits<double>::quiet_NaN();  // (value − ref)/|ref| × 100
  /// cg_transfer rows of a member that also ran about its own CG: the direct harmonic LSQ
  /// value and (transfer − direct)/|direct| × 100.
  double direct_value = std::numeric_limits<double>::quiet_NaN();
  double transfer_difference_pct = std::numeric_limits<double>::quiet_NaN();
};

/// The tidy rows: every member's rows (and, for a member without results, one empty row
/// for each quantity and method the others have), with references and, when "mesh.level"
/// is swept, the mesh study's error bars on the finest level of each point: the grid
/// convergence index of Celik et al. (2008) from the three finest levels, the change from
/// the next coarser level with two, or the reason there is none.
std::vector<SummaryRow> summary_rows(const SweepSummary& summary, std::span<const ReferencePoint> references);

/// Writes the files listed at the top into `folder`; returns them.
std::vector<std::filesystem::path> write_sweep_summary(const std::filesystem::path& folder, const SweepSummary& summary,
                                                       std::span<const ReferencePoint> references, bool png = true);

}  // namespace dynstab::postproc
