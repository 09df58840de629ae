// Post-processing: load histories (forces.csv) -> static and dynamic stability derivatives.
//
// Every function here is a pure function of saved data with an explicit reference point
// (docs/design.md, code style item 15): nothing reads the case file or the solver. Conventions (README,
// docs/design.md §5): lengths in D, x aft from the nose tip, standard body axes, Cm > 0 nose up,
// CN > 0 up, rates q* = qD/(2V), p* = pD/(2V), angles in the history in degrees, derivatives
// per radian. Solver time is non-dimensional (unit D/c∞), so V = M and ω = 2kM.
//
// Methods (paper Ch. 3):
//   harmonic pitch   Eqs. 3.1–3.9   Cmα, Cmq+Cmα̇ (and CNα, CNq+CNα̇) by least squares and Fourier
//   CPRM             Eqs. 3.10–3.13 Cmq+Cmα̇ from two constant pitch rates at a target α
//   CRRM             Eqs. 3.14–3.17 Clp from the roll-averaged rolling moment
//   CG transfer      rigid-body transfer of loads and derivatives between reference points
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dynstab/case_file.hpp"
#include "dynstab/case_schema.hpp"
#include "dynstab/kinematics.hpp"
#include "dynstab/load_history.hpp"

namespace dynstab::postproc {

// ---------------------------------------------------------------------------------------
// Load histories
// ---------------------------------------------------------------------------------------

/// A forces.csv in memory (dynstab/load_history.hpp, with its reader and writer).
using LoadHistory = io::LoadHistory;

/// A named group of wall families whose loads are summed (paper Fig. 4.20).
struct ComponentGroup {
  std::string name;                   // e.g. "fins"
  std::vector<std::string> families;  // e.g. fin1..fin4
};
/// The default split of the Basic Finner's families: "fins" (every family starting with
/// "fin"), "nose_body" (nose, body) and "base"; any other family becomes its own group.
/// Groups that would be empty are left out.
std::vector<ComponentGroup> default_components(const std::vector<std::string>& families);
/// Returns `history` with columns "<group>.<coef>" added for every group and coefficient:
/// the sums of the groups' patch columns. Every method below then works on a component by
/// naming its column (e.g. "fins.Cm"). Throws InputError for an unknown family.
LoadHistory with_components(const LoadHistory& history, const std::vector<ComponentGroup>& groups);
/// Largest |Σ_patches C − C_total| over rows and the six coefficients (0 without patches).
double patch_sum_mismatch(const LoadHistory& history);

// ---------------------------------------------------------------------------------------
// Forced harmonic pitch (paper §3.1)
// ---------------------------------------------------------------------------------------

/// α(t) = α0 + αA sin(ω (t − t0)), ω = 2kM in solver time (Eq. 3.1 with V = M c∞): the
/// harmonic pitch of dynstab/kinematics.hpp as a load history records it (degrees, t0).
struct HarmonicMotion {
  double alpha0_deg = 0.0;
  double amplitude_deg = 1.0;       // αA
  double reduced_frequency = 0.1;   // k = ωD/(2V), Eq. 3.2
  double mach = 1.0;                // M: V = M in units of c∞
  double t0 = 0.0;                  // start of the motion in the history's time
  double omega() const { return kinematics::rate_of_reduced(reduced_frequency, kinematics::speed_of_mach(mach)); }
  double period() const { return kinematics::period_of(omega()); }
  /// α(t) in degrees; its phase(t) is the φ = ω(t − t0) of Eqs. 3.3–3.9.
  kinematics::AngleSchedule alpha_deg() const { return {alpha0_deg, 0.0, amplitude_deg, omega(), t0}; }
};

struct HarmonicOptions {
  int skip_periods = 1;  // whole periods dropped at the start (the transient), ≥ 0
  int max_periods = 0;   // use at most this many periods after the skipped ones (0: all)
  /// Largest allowed |alpha_deg − α(t)| of the history against the motion, as a fraction
  /// of αA (catches a wrong k, Mach or amplitude); negative disables the check.
  double alpha_check = 0.01;
};

/// One fit of C(t) = A0 + A1 sin ω(t−t0) + A2 cos ω(t−t0) (Eq. 3.5) over a window, with the
/// derivatives it implies: static = A1/αA (Cmα, CNα per rad), damping = A2/(k αA)
/// (Cmq+Cmα̇, CNq+CNα̇; Eq. 3.8).
struct HarmonicCoefficients {
  double mean = 0.0;      // A0
  double in_phase = 0.0;  // A1
  double quadrature = 0.0;  // A2
  double static_derivative = 0.0;
  double damping = 0.0;
};

/// The fits of one window: least squares (Eqs. 3.6–3.7, samples inside the window) and
/// Fourier (Eq. 3.9 and its sine and mean counterparts, trapezoidal rule, window ends
/// interpolated linearly).
struct HarmonicWindow {
  int first_period = 0;  // 0-based index of the first period in the window
  int n_periods = 0;
  double t_begin = 0.0;
  double t_end = 0.0;
  std::size_t n_samples = 0;
  HarmonicCoefficients lsq;
  HarmonicCoefficients fourier;
  double rms_residual = 0.0;  // of the LSQ fit
};

struct HarmonicResult {
  std::string coefficient;             // the column fitted, e.g. "Cm", "CN", "fins.Cm"
  HarmonicMotion motion;
  HarmonicWindow all;                  // every used period together (the reported values)
  std::vector<HarmonicWindow> periods; // each used period alone (convergence)
  /// Fourier − LSQ of the reported damping and static derivative.
  double damping_difference() const { return all.fourier.damping - all.lsq.damping; }
  double static_difference() const {
    return all.fourier.static_derivative - all.lsq.static_derivative;
  }
};

/// Fits samples (t, c) of a harmonic pitch. Periods start at t0 + jT; the ones wholly
/// inside [t.front(), t.back()] count, the first `skip_periods` are dropped. Throws
/// InputError if no whole period is left (the message says how many there are).
HarmonicResult fit_harmonic(std::span<const double> t, std::span<const double> c,
                            const HarmonicMotion& motion, const HarmonicOptions& options = {});
/// Same on a column of a history; checks alpha_deg against the motion (CheckError).
HarmonicResult fit_harmonic(const LoadHistory& history, std::string_view coefficient,
                            const HarmonicMotion& motion, const HarmonicOptions& options = {});

// ---------------------------------------------------------------------------------------
// Constant pitch rate (CPRM, paper §3.2, Eqs. 3.10–3.13)
// ---------------------------------------------------------------------------------------

/// A coefficient of a constant-rate history read at one angle of attack.
struct CprmPoint {
  double alpha_deg = 0.0;
  double q_star = 0.0;   // mean q_star of the history around the target
  double value = 0.0;    // C at the target: interpolated linearly in alpha_deg, or the
                         // tangent line's value there if CprmOptions::smooth
  double slope = 0.0;    // dC/dα per rad: least-squares line over ±half_width (tangent)
  double time = 0.0;     // time at which the history crosses the target
};

struct CprmOptions {
  double tangent_half_width_deg = 0.1;  // window of the tangent fit around the target
  bool smooth = false;  // read C from the tangent line (noisy histories), not the two samples
};

/// Reads `coefficient` of a CPRM history at `alpha_deg` (alpha_deg must cross it exactly
/// once; a target up to one step beyond either end is extrapolated from the end interval,
/// for a run whose last step stops just short of alpha_end). Throws InputError naming the
/// file if the target is not reached.
CprmPoint cprm_point(const LoadHistory& history, std::string_view coefficient, double alpha_deg,
                     const CprmOptions& options = {});
/// Eq. 3.13: (C1 − C2)/(q1* − q2*). Throws InputError if the rates are equal or the
/// points are at different angles.
double cprm_damping(const CprmPoint& run1, const CprmPoint& run2);

/// A static curve C(α) (e.g. from static runs), interpolated linearly, for the single-run
/// CPRM variant.
struct StaticCurve {
  std::vector<double> alpha_deg;  // strictly increasing
  std::vector<double> value;
  double at(double alpha) const;  // throws InputError outside the curve
};
/// Single run against a static curve: (C(α; q*) − C_static(α)) / q* (Eq. 3.11 with q2* = 0).
double cprm_damping(const CprmPoint& run, const StaticCurve& static_curve);

// ---------------------------------------------------------------------------------------
// Constant roll rate (CRRM, paper Eqs. 3.14–3.17)
// ---------------------------------------------------------------------------------------

enum class RollWindow {
  fin_passages,  // whole periods of 360°/n_fins of roll angle
  revolutions,   // whole periods of 360°
  after_angle,   // everything after skip_deg of roll (at α = 0 Cl does not depend on φ)
};
/// "fin_passages", "revolutions", "after_angle"; InputError listing them otherwise.
RollWindow parse_roll_window(std::string_view name);
std::string_view to_string(RollWindow window);

struct RollOptions {
  RollWindow window = RollWindow::fin_passages;
  int n_fins = 4;
  int skip_periods = 1;   // fin passages / revolutions dropped at the start (transient)
  double skip_deg = 0.0;  // for after_angle
};

/// The time average of a coefficient over whole roll periods after the transient (time
/// average = roll-angle average at constant p*), and the per-period averages.
struct RollAverage {
  std::string coefficient;
  double p_star = 0.0;  // mean p_star over the window
  double mean = 0.0;    // C̄ over the window
  double phi_begin_deg = 0.0;
  double phi_end_deg = 0.0;
  std::vector<double> per_period;  // C̄ of each whole period in the window
};

/// Throws InputError naming the file if the history does not roll far enough.
RollAverage roll_average(const LoadHistory& history, std::string_view coefficient = "Cl",
                         const RollOptions& options = {});
/// Eq. 3.16: (C̄2 − C̄1)/(p2* − p1*).
double crrm_damping(const RollAverage& run1, const RollAverage& run2);
/// Eq. 3.17 (Cl0 = 0 by roll symmetry): C̄/p*.
double crrm_damping(const RollAverage& run);

// ---------------------------------------------------------------------------------------
// Static coefficients
// ---------------------------------------------------------------------------------------

/// Mean of a column over the last `n_last` rows (a converged steady run).
double static_value(const LoadHistory& history, std::string_view coefficient, int n_last = 1);
/// Finite-difference slope per radian between two static runs at different alpha_deg.
double static_slope(const LoadHistory& run1, const LoadHistory& run2, std::string_view coefficient,
                    int n_last = 1);

// ---------------------------------------------------------------------------------------
// Reference-point (CG) transfer
// ---------------------------------------------------------------------------------------

/// Moves the six body-axis coefficients from the point (x_a, 0, 0) to (x_b, 0, 0), x aft in
/// D: M_b = M_a + (r_a − r_b) × F gives Cm_b = Cm_a + CN (x_b − x_a),
/// Cn_b = Cn_a + CY (x_b − x_a), forces and Cl unchanged.
struct Coefficients {
  double CA = 0, CY = 0, CN = 0, Cl = 0, Cm = 0, Cn = 0;
};
Coefficients transfer_static(const Coefficients& about_a, double x_a, double x_b);
/// Same transfer applied to every row of a history (totals and every patch/component):
/// the loads of the same motion, about another point (the motion itself is unchanged).
LoadHistory transfer_history(const LoadHistory& history, double x_a, double x_b);

/// Longitudinal derivatives about one reference point, per rad and per q*.
struct PitchDerivatives {
  double x_ref = 0.0;      // reference point, D from the nose tip
  double CN_alpha = 0.0;
  double Cm_alpha = 0.0;
  double CN_damping = 0.0;  // CNq + CNα̇
  double Cm_damping = 0.0;  // Cmq + Cmα̇
};
/// Derivatives about x_b from those about x_a, linear model of Eqs. 3.3 and 3.11. With
/// d = x_b − x_a, a pitch about b at rate q* is, seen from a, a pitch plus a plunge
/// α_a = α_b − 2 d q*; then
///   CNα_b = CNα_a,   Cmα_b = Cmα_a + d CNα_a,
///   (CNq+CNα̇)_b = (CNq+CNα̇)_a − 2 d CNα_a,
///   (Cmq+Cmα̇)_b = (Cmq+Cmα̇)_a + d [(CNq+CNα̇)_a − 2 Cmα_a] − 2 d² CNα_a.
/// Needs one harmonic (or CPRM) pitch run about x_a with its Cm and CN responses; see
/// docs/postproc.md for what it cannot give (the O(k²) in-phase terms).
PitchDerivatives transfer_pitch(const PitchDerivatives& about_a, double x_b);

// ---------------------------------------------------------------------------------------
// The tidy derivative table (derivatives.csv, derivatives.json)
// ---------------------------------------------------------------------------------------

/// CNq_plus_CNalphadot: the normal-force damping CNq + CNα̇ of the harmonic fit of CN
/// (Eq. 3.8 on CN), the sum the CG transfer needs beside Cmq + Cmα̇.
enum class Quantity { CA, CN, Cm, Cm_alpha, CN_alpha, Cmq_plus_Cmalphadot, Clp, CNq_plus_CNalphadot };
/// cg_transfer: the harmonic LSQ derivatives of a run about another CG, moved to this
/// row's CG by transfer_pitch (a sweep over the CG runs its motions once).
enum class Method { static_run, harmonic_lsq, harmonic_fourier, cprm, crrm, cg_transfer };
std::string_view to_string(Quantity quantity);  // "CA", ..., "Cmq_plus_Cmalphadot", "Clp"
std::string_view to_string(Method method);      // "static", "harmonic_lsq", ...
Quantity parse_quantity(std::string_view name);  // InputError listing the choices
Method parse_method(std::string_view name);
/// The unit of a quantity in the tables: derivatives are per radian ("1/rad"; the damping
/// derivatives per radian of q* = qD/(2V) or p* = pD/(2V)), coefficients "1".
std::string_view unit_of(Quantity quantity);
/// The Missile DATCOM output name of a quantity (CA, CN, CM, CNA, CMA, CMQ+CMAD,
/// CNQ+CNAD, CLLP): DATCOM prints Cmq and Cmα̇ apart, so a damping sum is named as the
/// sum of its two columns (README, "Missile DATCOM names").
std::string_view datcom_name(Quantity quantity);
/// True for the quantities that change with the moment reference point: the pitching
/// moment and its derivatives, and the normal-force damping ((CNq+CNα̇)_b = (CNq+CNα̇)_a
/// − 2 d CNα, transfer_pitch).
bool depends_on_cg(Quantity quantity);

/// One row: columns case, mach, alpha_deg, cg_xD, quantity, method, value, mesh_level,
/// cells, wall_s, converged, then unit (unit_of), reference_value, reference_source (the
/// nearest published value, add_references) and datcom_name. Unknown mesh_level (−1),
/// cells (−1), wall_s and reference_value (NaN) are written empty in CSV and null in JSON.
/// converged is false when a solve behind the value stopped at its iteration limit before
/// its criteria held: the value is marked, not used as if it had converged.
struct DerivativeRow {
  std::string case_name;
  double mach = 0.0;
  double alpha_deg = 0.0;
  double cg_xD = 0.0;
  Quantity quantity = Quantity::Cm;
  Method method = Method::static_run;
  double value = 0.0;
  int mesh_level = -1;
  std::int64_t cells = -1;
  double wall_s = std::numeric_limits<double>::quiet_NaN();
  bool converged = true;
  double reference_value = std::numeric_limits<double>::quiet_NaN();  // NaN: no reference near enough
  std::string reference_source;  // reference_citation of it, "" when none
};

std::string format_derivatives_csv(std::span<const DerivativeRow> rows);
std::string format_derivatives_json(std::span<const DerivativeRow> rows);
/// Parses derivatives.csv text (as written above, or without the columns after
/// converged, as tables before them were written); InputError "<source>:<line>: ...".
std::vector<DerivativeRow> parse_derivatives_csv(std::string_view text, const std::string& source);
/// Writes <folder>/derivatives.csv and <folder>/derivatives.json atomically.
void write_derivatives(const std::filesystem::path& folder, std::span<const DerivativeRow> rows);

/// What a row says about the run it came from (the table columns other than quantity,
/// method and value).
struct RunInfo {
  std::string case_name;
  double mach = 0.0;
  double alpha_deg = 0.0;
  double cg_xD = 0.0;
  int mesh_level = -1;
  std::int64_t cells = -1;
  double wall_s = std::numeric_limits<double>::quiet_NaN();
  bool converged = true;  // every solve behind the row met its convergence criteria
};
DerivativeRow make_row(const RunInfo& run, Quantity quantity, Method method, double value);
/// The eight rows of one harmonic run: Cm_alpha, CN_alpha, Cmq_plus_Cmalphadot,
/// CNq_plus_CNalphadot by harmonic_lsq, then the same by harmonic_fourier, from the fits of
/// its Cm and CN (Eq. 3.8; the values of <motion>_periods.csv's "all" rows).
std::vector<DerivativeRow> harmonic_rows(const RunInfo& run, const HarmonicResult& cm, const HarmonicResult& cn);
/// The derivatives about x_ref of one harmonic run's Cm and CN fits, for transfer_pitch;
/// `method` harmonic_lsq or harmonic_fourier.
PitchDerivatives pitch_derivatives(const HarmonicResult& cm, const HarmonicResult& cn, double x_ref, Method method);

/// One component's share of a derivative (paper Fig. 4.20). The methods are linear in
/// the loads, so the shares of a complete split sum to the total.
struct ComponentValue {
  std::string component;  // "total" or a ComponentGroup name
  Quantity quantity = Quantity::Cm;
  Method method = Method::static_run;
  double value = 0.0;
};
/// Cm_alpha, CN_alpha, Cmq_plus_Cmalphadot (LSQ and Fourier) of the total and each group.
std::vector<ComponentValue> harmonic_components(const LoadHistory& history, const std::vector<ComponentGroup>& groups,
                                                const HarmonicMotion& motion, const HarmonicOptions& options = {});
/// Cmq_plus_Cmalphadot (Eq. 3.13) of the total and each group from two CPRM runs.
std::vector<ComponentValue> cprm_components(const LoadHistory& run1, const LoadHistory& run2,
                                            const std::vector<ComponentGroup>& groups, double alpha_deg,
                                            const CprmOptions& options = {});
/// Clp (Eq. 3.16, or 3.17 when `run2` is null) of the total and each group.
std::vector<ComponentValue> crrm_components(const LoadHistory& run1, const LoadHistory* run2,
                                            const std::vector<ComponentGroup>& groups, const RollOptions& options = {});
/// CSV with columns case, mach, alpha_deg, cg_xD, component, quantity, method, value.
std::string format_components_csv(const RunInfo& run, std::span<const ComponentValue> values);
/// Writes <folder>/derivative_components.csv atomically.
void write_components(const std::filesystem::path& folder, const RunInfo& run, std::span<const ComponentValue> values);

/// One published reference value (data/reference/, its README cites every source).
struct ReferencePoint {
  double mach = 0.0;
  std::string alpha;  // as printed ("0", "0 (small-yaw)")
  std::string cg;     // "5.5", "6.1", "unknown", ""
  std::string quantity_label;
  Quantity quantity = Quantity::Cm;
  double value = 0.0;
  std::string source;
  std::string table_fig;  // "Table IX multi-fit group", "Fig.7 ...", ...
  std::string kind;       // experiment_free_flight, cfd_rans_fluent, ...
  std::string precision;
};
/// Reads one refdata CSV (mach, alpha_deg, cg_xD, quantity, value, source, table_fig, kind,
/// precision, notes). Rows whose quantity maps to none of ours (e.g. Cmq alone) are skipped.
std::vector<ReferencePoint> read_reference_csv(const std::filesystem::path& path);
/// Same on CSV text; `source` names it in errors.
std::vector<ReferencePoint> parse_reference_csv(std::string_view text, const std::string& source);
/// Every *.csv reference of a folder except geometry.csv.
std::vector<ReferencePoint> read_references(const std::filesystem::path& folder);
/// The tables of data/reference/ as compiled into the library (the same rows as
/// read_references on that folder, in file-name order).
std::vector<ReferencePoint> builtin_references();

/// The nearest reference to a computed value: same quantity, Mach within 0.1 (the
/// free-flight Table IX multi-fit preferred to a single shot within that band), the same
/// CG within 0.05 D where the quantity depends on it (depends_on_cg), α within 0.5°;
/// linear-theory reductions are not used. Null when none.
const ReferencePoint* nearest_reference(const DerivativeRow& row, std::span<const ReferencePoint> references);
/// How the tables cite a reference: "<source>, <table> (<kind>, CG <cg>), M <mach>".
std::string reference_citation(const ReferencePoint& reference);
/// Sets reference_value and reference_source of every row to its nearest reference's
/// (NaN and "" where there is none, never 0).
void add_references(std::span<DerivativeRow> rows, std::span<const ReferencePoint> references);

// ---------------------------------------------------------------------------------------
// Plots (CSV + gnuplot script + PNG)
// ---------------------------------------------------------------------------------------

/// Writes <stem>.csv (period, used, time, alpha_deg, <coef>, one block of rows per whole
/// period), <stem>.gp and, if `png`, <stem>.png: the hysteresis loops C(α) of a harmonic
/// run (paper Figs. 4.6, 4.8), with the fitted slope line C = A0 + Cα (α − α0) and, given a
/// `reference` (of the static derivative: Cm_alpha for Cm), its slope through the same
/// point; the title gives the fitted derivatives per radian. Returns the files written.
std::vector<std::filesystem::path> plot_hysteresis(const std::filesystem::path& stem,
                                                   const LoadHistory& history,
                                                   std::string_view coefficient,
                                                   const HarmonicMotion& motion,
                                                   const HarmonicOptions& options = {},
                                                   bool png = true,
                                                   const ReferencePoint* reference = nullptr);
/// C(α) of CPRM runs with their tangents at the target (paper Fig. 4.10):
/// <stem>.csv (run, q_star, alpha_deg, <coef>, tangent), .gp, .png.
std::vector<std::filesystem::path> plot_cprm(const std::filesystem::path& stem,
                                             std::span<const LoadHistory> runs,
                                             std::string_view coefficient, double alpha_deg,
                                             const CprmOptions& options = {}, bool png = true);
/// Roll damping of a CRRM motion (paper Eqs. 3.16, 3.17): left, C(φ) of each run with its
/// average over the window roll_average uses; right, the averages against p* with the
/// line C̄ = C0 + Clp p* (through both runs, or through 0 for one, Cl0 = 0 by roll
/// symmetry). The title gives Clp per radian of p*. <stem>.csv (run, p_star, phi_deg,
/// <coef>, in_window), .gp, .png. A rotating-frame run's loads are one per degree of
/// roll and constant: its line is flat.
std::vector<std::filesystem::path> plot_crrm(const std::filesystem::path& stem,
                                             std::span<const LoadHistory> runs,
                                             std::string_view coefficient, const RollOptions& options,
                                             bool png = true);
/// A derivative against Mach: every method of `rows` for `quantity` as one series, the
/// references of that quantity overlaid (points, one series per kind and CG). Writes
/// <stem>.csv (the plotted values), .gp, .png.
std::vector<std::filesystem::path> plot_vs_mach(const std::filesystem::path& stem,
                                                std::span<const DerivativeRow> rows,
                                                Quantity quantity,
                                                std::span<const ReferencePoint> references,
                                                bool png = true);
/// One point of a curve against the CG station.
struct CgPoint {
  std::string series;  // e.g. "fins, harmonic_lsq"
  double cg_xD = 0.0;
  double value = 0.0;
};
/// A derivative against the CG station (paper Fig. 4.20), one line per series.
/// Writes <stem>.csv, .gp, .png.
std::vector<std::filesystem::path> plot_vs_cg(const std::filesystem::path& stem, Quantity quantity,
                                              std::span<const CgPoint> points, bool png = true);

/// The convergence of a steady or pseudo-time solve from its residuals.csv (written by the
/// solver: iteration, the L2 norm of each equation's residual, CFL, load change): each
/// residual divided by its largest value over the first five iterations (at α = 0 the first
/// y and z momentum residuals are round-off), and the load change on the right axis, both
/// on log scales. Writes <stem>.csv (the history as read: with the history's own stem,
/// the same file), .gp, .png.
std::vector<std::filesystem::path> plot_convergence(const std::filesystem::path& stem,
                                                    const std::filesystem::path& residuals_csv,
                                                    const std::string& title, bool png = true);

/// Runs `gnuplot <script>` (in the script's folder). Throws IoError if gnuplot is not on
/// PATH (install gnuplot-nox) or fails, with its error output.
void run_gnuplot(const std::filesystem::path& script);
/// True if a gnuplot executable is on PATH.
bool gnuplot_available();

// ---------------------------------------------------------------------------------------
// The derive stage: every method on the runs of one case (`dynstab derive`)
// ---------------------------------------------------------------------------------------

/// The [derive] table of a case file.
struct DeriveConfig {
  HarmonicOptions harmonic;                 // skip_periods, max_periods
  CprmOptions cprm;                         // tangent_half_width_deg, smooth
  /// Target α of CPRM; NaN: where the runs end (the angle of interest, paper Table 4.5).
  double cprm_alpha_deg = std::numeric_limits<double>::quiet_NaN();
  RollOptions roll{RollWindow::fin_passages, 4, 1, 10.0};  // window, skip_periods, skip_deg
                                                           // (n_fins comes from the geometry)
  bool roll_auto = true;                    // roll_window = "auto": whole fin passages when the
                                            // run has enough, else after_angle
  int static_last_rows = 1;                 // rows averaged for the static coefficients
  std::vector<double> cg_stations;          // CG stations (D) to transfer the derivatives to
  bool components = true;                   // per-component shares (Fig. 4.20)
  bool plots = true;                        // PNGs (gnuplot); CSV and scripts always

  /// Reads [derive] (the keys of derive_keys()).
  static DeriveConfig from_section(Section section);
  /// Canonical text of every parameter (for stage hashes).
  std::string canonical() const;
};

/// The declarations of the [derive] keys (dynstab/case_schema.hpp).
const KeyTable<DeriveConfig>& derive_keys();

/// One harmonic pitch run: its history and the motion it follows.
struct HarmonicInput {
  std::string name;  // the motion's name (file names, and the case column if several)
  LoadHistory history;
  HarmonicMotion motion;
  double wall_s = std::numeric_limits<double>::quiet_NaN();
  bool converged = true;  // the run met its convergence criteria (DerivativeRow::converged)
};
/// The runs of one constant-rate motion (CPRM or CRRM): two rates, or one.
struct RateInput {
  std::string name;
  std::vector<LoadHistory> runs;
  double wall_s = std::numeric_limits<double>::quiet_NaN();  // all runs together
  bool converged = true;  // every run met its convergence criteria
};

struct DeriveInputs {
  RunInfo run;                       // case, Mach, α, CG, mesh level, cells (wall_s unused)
  std::optional<LoadHistory> steady; // the converged steady run at the case's attitude
  double steady_wall_s = std::numeric_limits<double>::quiet_NaN();
  bool steady_converged = true;
  /// Harmonic runs about another CG (transfer_from_cg), whose derivatives are moved to
  /// run.cg_xD as cg_transfer rows; the steady run may be about that CG too
  /// (steady_about_transfer_cg): its static rows are then moved exactly.
  std::vector<HarmonicInput> transfer_harmonic;
  double transfer_from_cg = std::numeric_limits<double>::quiet_NaN();
  bool steady_about_transfer_cg = false;
  std::vector<HarmonicInput> harmonic;
  std::vector<RateInput> cprm;
  std::vector<RateInput> crrm;
  int n_fins = 4;
  /// What the rows' reference_value and reference_source, and the loops' reference slope,
  /// come from: the compiled-in data/reference/ tables unless a caller says otherwise.
  std::vector<ReferencePoint> references = builtin_references();
};

struct DeriveResult {
  std::vector<DerivativeRow> rows;         // derivatives.csv / .json
  std::vector<DerivativeRow> transferred;  // cg_transfer.csv: the rows moved to cg_stations
  std::vector<ComponentValue> components;  // derivative_components.csv
  std::vector<std::filesystem::path> files;  // everything written
};

/// Applies every method to the inputs and writes into `folder`: derivatives.csv/.json,
/// derivative_components.csv, cg_transfer.csv (with cg_stations), <harmonic>_periods.csv
/// (per-period values), and the plots (<harmonic>_hysteresis_Cm, <cprm>_Cm, <crrm>_Cl,
/// cg_components_damping). Errors name the run. Every file is written atomically.
DeriveResult derive(const DeriveInputs& inputs, const DeriveConfig& config, const std::filesystem::path& folder);

/// The table as aligned text for the terminal.
std::string format_derivatives_text(std::span<const DerivativeRow> rows);

/// For a sweep: <quantity>_vs_mach plots of every quantity in `rows` with the references.
std::vector<std::filesystem::path> plot_sweep(const std::filesystem::path& folder,
                                              std::span<const DerivativeRow> rows,
                                              std::span<const ReferencePoint> references, bool png = true);

}  // namespace dynstab::postproc
