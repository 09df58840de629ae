// Small signal helpers shared by the post-processing methods (internal header).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dynstab::postproc {
struct ReferencePoint;
}

namespace dynstab::postproc::detail {

/// The CSVs of data/reference/ compiled into the library (name, text), in name order;
/// defined in the generated reference_tables.cpp (cmake/EmbedReferenceTables.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& reference_tables();

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;

/// Linear interpolation of samples (t, f) at `x`; t strictly increasing, x inside.
double interpolate(std::span<const double> t, std::span<const double> f, double x);

/// ∫_a^b f(t) w(t) dt by the trapezoidal rule on the samples inside [a, b], the values at
/// a and b interpolated linearly (Eq. 3.9's quadrature on windows that need not fall on
/// samples). Requires t.front() ≤ a < b ≤ t.back().
double integrate(std::span<const double> t, std::span<const double> f, double a, double b,
                 const std::function<double(double)>& w);

/// Indices [first, last) of the samples with a − tol ≤ t ≤ b + tol.
std::pair<std::size_t, std::size_t> sample_range(std::span<const double> t, double a, double b);

/// "<source>: " or "" when the source is empty, for error messages.
std::string where(const std::string& source);

/// Fields of one CSV line (RFC 4180 quotes: "a,b" and "" inside quotes), trimmed of
/// surrounding blanks outside quotes. Throws std::invalid_argument on an unclosed quote.
std::vector<std::string> split_csv(std::string_view line);
/// A CSV field, quoted if it holds a comma, quote or newline.
std::string csv_field(std::string_view s);

/// Shortest round-trip text of a double.
std::string format_number(double v);

/// The leading number of a reference's α or CG text ("0 (small-yaw)" -> 0); NaN if none.
double leading_number(const std::string& s);

/// A gnuplot single-quoted string ('it''s').
std::string gp_string(std::string_view s);

/// A plot legend's name for a reference's series: source, table and kind, e.g.
/// "Dupuis&Hathaway 1997, Table IX (experiment_free_flight, CG 5.5)".
std::string reference_label(const ReferencePoint& r);

/// Writes <stem>.csv and <stem>.gp and, if `png`, runs the script (which must write to
/// the gnuplot variable `outfile`) into <stem>.png atomically. Returns the files written.
std::vector<std::filesystem::path> emit_plot(const std::filesystem::path& stem, const std::string& csv,
                                             const std::string& script, bool png);

}  // namespace dynstab::postproc::detail
