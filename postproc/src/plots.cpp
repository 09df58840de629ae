// Plots: a tidy CSV of the plotted values, a gnuplot script that reads it, and the PNG the
// script makes (gnuplot from Debian's gnuplot-nox, run in the script's folder).
#include <fstream>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "dynstab/residual_history.hpp"
#include "signal.hpp"

namespace dynstab::postproc {
namespace fs = std::filesystem;
namespace {

using detail::deg;

/// In a forked child before exec: closes every descriptor but stdin, stdout and stderr.
/// Other tasks of the pipeline run in threads of this process with CGNS (HDF5) files
/// open; a child that kept their descriptors would keep HDF5's lock on them while gnuplot
/// runs, and the task's next open of its file would fail.
void close_inherited_files() {
  for (int fd = 3; fd < 65536; ++fd) ::close(fd);
}
using detail::gp_string;


std::string preamble(const fs::path& stem, std::string_view what) {
  const std::string png = stem.filename().string() + ".png";
  std::string s;
  s += "# " + std::string(what) + "\n";
  s += "# Written by dynstab; run `gnuplot " + stem.filename().string() + ".gp` in this folder.\n";
  s += "if (!exists(\"outfile\")) outfile = " + gp_string(png) + "\n";
  s += "set terminal pngcairo size 960,680 enhanced font ',11'\n";
  s += "set output outfile\n";
  s += "set datafile separator ','\n";
  s += "set grid\n";
  s += "set key outside right top\n";
  return s;
}

fs::path with_suffix(const fs::path& stem, std::string_view suffix) {
  return stem.parent_path() / (stem.filename().string() + std::string(suffix));
}

/// Six significant digits, for titles.
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The derivatives a harmonic fit of a coefficient column gives (Eq. 3.8), as titles name
/// them: "Cm_alpha" and "Cmq + Cm_alphadot" for Cm, the same for CN, and for a
/// component's column ("fins.Cm") those of its coefficient with the component.
struct FitNames {
  std::string static_derivative;
  std::string damping;
};
FitNames fit_names(std::string_view column) {
  const std::size_t dot = column.rfind('.');
  const std::string c(dot == std::string_view::npos ? column : column.substr(dot + 1));
  const std::string of = dot == std::string_view::npos ? "" : " of " + std::string(column.substr(0, dot));
  return {c + "_alpha" + of, c + "q + " + c + "_alphadot" + of};
}

/// The first `n` blank-separated words of `s`.
std::string words(std::string_view s, int n) {
  std::size_t pos = 0;
  for (int i = 0; i < n; ++i) {
    pos = s.find(' ', i == 0 ? 0 : pos + 1);
    if (pos == std::string_view::npos) return std::string(s);
  }
  return std::string(s.substr(0, pos));
}


}  // namespace

/// "Dupuis&Hathaway 1997, Table IX (experiment_free_flight, CG 5.5)": one series per
/// source, table and kind (Table VIII single shots, Table IX per-Mach fits, ...).
std::string detail::reference_label(const ReferencePoint& r) {
  const bool table = r.table_fig.rfind("Table ", 0) == 0;
  const bool et_al = words(r.source, 2).ends_with(" et");  // "Bunescu et al. 2024"
  std::string label = words(r.source, et_al ? 4 : 2) + ", " + words(r.table_fig, table ? 2 : 1);
  if (r.quantity_label.find("linear theory") != std::string::npos) label += " linear theory";
  label += " (" + r.kind;
  if (!r.cg.empty()) label += ", CG " + r.cg;
  return label + ")";
}

std::vector<fs::path> detail::emit_plot(const fs::path& stem, const std::string& csv, const std::string& script, bool png) {
  std::vector<fs::path> files = {with_suffix(stem, ".csv"), with_suffix(stem, ".gp")};
  write_file_atomic(files[0], csv);
  write_file_atomic(files[1], script);
  if (png) {
    AtomicOutput out(with_suffix(stem, ".png"));
    // The script names the final PNG; point it at the temporary file for an atomic write.
    const std::string set_out = "outfile=" + gp_string(out.temp_path().filename().string());
    const fs::path dir = files[1].parent_path().empty() ? fs::path(".") : files[1].parent_path();
    const std::string script_name = files[1].filename().string();
    // Fork/exec rather than a shell: no quoting of paths.
    int err_pipe[2];
    if (::pipe(err_pipe) != 0) throw IoError("gnuplot: cannot create a pipe");
    const pid_t pid = ::fork();
    if (pid < 0) throw IoError("gnuplot: cannot fork");
    if (pid == 0) {
      ::close(err_pipe[0]);
      ::dup2(err_pipe[1], STDERR_FILENO);
      ::dup2(err_pipe[1], STDOUT_FILENO);
      close_inherited_files();
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      ::execlp("gnuplot", "gnuplot", "-e", set_out.c_str(), script_name.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(err_pipe[1]);
    std::string messages;
    char buf[4096];
    for (ssize_t n; (n = ::read(err_pipe[0], buf, sizeof buf)) > 0;) messages.append(buf, static_cast<std::size_t>(n));
    ::close(err_pipe[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (rc == 127) {
      throw IoError(files[1].string() + ": gnuplot is not installed (apt-get install gnuplot-nox, see scripts/setup); "
                    "the CSV and the script were written");
    }
    if (rc != 0 || !fs::exists(out.temp_path())) {
      throw IoError(files[1].string() + ": gnuplot failed (exit " + std::to_string(rc) + "): " + messages);
    }
    out.commit();
    files.push_back(out.target());
  }
  return files;
}

/// A gnuplot single-quoted string.
std::string detail::gp_string(std::string_view s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'') out += '\'';
    out += ch;
  }
  return out + "'";
}

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string_view rest(path);
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    if (dir.empty()) continue;
    const fs::path exe = fs::path(dir) / "gnuplot";
    if (::access(exe.c_str(), X_OK) == 0) return true;
  }
  return false;
}

void run_gnuplot(const fs::path& script) {
  if (!gnuplot_available()) {
    throw IoError(script.string() + ": gnuplot is not on PATH (apt-get install gnuplot-nox, see scripts/setup)");
  }
  const fs::path dir = script.parent_path().empty() ? fs::path(".") : script.parent_path();
  const pid_t pid = ::fork();
  if (pid < 0) throw IoError("gnuplot: cannot fork");
  if (pid == 0) {
    close_inherited_files();
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execlp("gnuplot", "gnuplot", script.filename().c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (rc != 0) throw IoError(script.string() + ": gnuplot failed (exit " + std::to_string(rc) + ")");
}

std::vector<fs::path> plot_hysteresis(const fs::path& stem, const LoadHistory& history, std::string_view coefficient,
                                      const HarmonicMotion& motion, const HarmonicOptions& options, bool png,
                                      const ReferencePoint* reference) {
  const HarmonicResult fit = fit_harmonic(history, coefficient, motion, options);
  const auto& t = history.column("time");
  const auto& a = history.column("alpha_deg");
  const auto& c = history.column(coefficient);
  const double T = motion.period();
  const int used_first = fit.all.first_period;
  const int used_end = used_first + fit.all.n_periods;

  // 1. Every whole period from the start of the motion; the used ones flagged.
  std::string csv = "period,used,time,alpha_deg," + detail::csv_field(coefficient) + "\n";
  std::vector<int> shown;
  for (int j = 0; motion.t0 + (j + 1) * T <= t.back() + 1e-9 * T; ++j) {
    const auto [lo, hi] = detail::sample_range(t, motion.t0 + j * T, motion.t0 + (j + 1) * T);
    if (hi <= lo) continue;
    shown.push_back(j);
    const bool used = j >= used_first && j < used_end;
    for (std::size_t i = lo; i < hi; ++i) {
      csv += std::to_string(j + 1) + ',' + (used ? "1" : "0") + ',' + detail::format_number(t[i]) + ',' +
             detail::format_number(a[i]) + ',' + detail::format_number(c[i]) + '\n';
    }
  }

  // 2. One loop per period (paper Figs. 4.6, 4.8), the fitted derivatives in the title: the
  // damping is the loop's opening (A2, Eq. 3.8), the static derivative its slope (A1).
  const FitNames names = fit_names(coefficient);
  const std::string per_rad = " [1/rad]: LSQ ";
  const std::string per_q = " [1/rad of q* = qD/(2V)]: LSQ ";
  std::ostringstream gp;
  gp << preamble(stem, "Hysteresis loops " + std::string(coefficient) + "(alpha), one per period");
  gp << "set terminal pngcairo size 960,800 enhanced font ',11'\nset output outfile\n"
     << "set key below left Left reverse noenhanced\n";
  gp << "set xlabel 'alpha [deg]'\nset ylabel " << gp_string(std::string(coefficient) + " [1]") << " noenhanced\n";
  gp << "set title "
     << gp_string(std::string(coefficient) + "(alpha): k = " + detail::format_number(motion.reduced_frequency) +
                  ", M = " + detail::format_number(motion.mach) + ", amplitude " +
                  detail::format_number(motion.amplitude_deg) + " deg")
     << " . \"\\n\" . "
     << gp_string(names.damping + per_q + short_number(fit.all.lsq.damping) + ", Fourier " +
                  short_number(fit.all.fourier.damping))
     << " . \"\\n\" . "
     << gp_string(names.static_derivative + per_rad + short_number(fit.all.lsq.static_derivative) + ", Fourier " +
                  short_number(fit.all.fourier.static_derivative))
     << " noenhanced\n";
  // The slope lines through the loop's centre (alpha0, A0); the x axis is in degrees.
  gp << "alpha0 = " << detail::format_number(motion.alpha0_deg) << "\nmean = " << detail::format_number(fit.all.lsq.mean)
     << "\nfitted_slope(a) = mean + " << detail::format_number(fit.all.lsq.static_derivative) << " * (a - alpha0) * "
     << detail::format_number(deg) << "\n";
  if (reference) {
    gp << "reference_slope(a) = mean + " << detail::format_number(reference->value) << " * (a - alpha0) * "
       << detail::format_number(deg) << "\n";
  }
  gp << "plot \\\n";
  const std::string data = gp_string(with_suffix(stem, ".csv").filename().string());
  for (const int j : shown) {
    const bool used = j >= used_first && j < used_end;
    gp << "  " << data << " skip 1 using 4:(column(1) == " << j + 1 << " ? column(5) : NaN) with lines lw 2"
       << (used ? "" : " dt 2") << " title " << gp_string("period " + std::to_string(j + 1) + (used ? "" : " (skipped)"))
       << ", \\\n";
  }
  gp << "  fitted_slope(x) with lines dt 3 lw 2 lc rgb '#404040' title "
     << gp_string("fitted " + names.static_derivative + " " + short_number(fit.all.lsq.static_derivative) + " 1/rad (LSQ)");
  if (reference) {
    gp << ", \\\n  reference_slope(x) with lines dt 2 lw 2 lc rgb '#b05000' title "
       << gp_string("reference " + short_number(reference->value) + " 1/rad: " + reference_citation(*reference));
  }
  gp << "\n";
  return detail::emit_plot(stem, csv, gp.str(), png);
}

std::vector<fs::path> plot_cprm(const fs::path& stem, std::span<const LoadHistory> runs, std::string_view coefficient,
                                double alpha_deg, const CprmOptions& options, bool png) {
  if (runs.empty()) throw InputError("CPRM plot: no runs");
  std::string csv = "run,q_star,alpha_deg," + detail::csv_field(coefficient) + ",tangent\n";
  std::vector<CprmPoint> points;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const CprmPoint p = cprm_point(runs[r], coefficient, alpha_deg, options);
    points.push_back(p);
    const auto& a = runs[r].column("alpha_deg");
    const auto& c = runs[r].column(coefficient);
    for (std::size_t i = 0; i < a.size(); ++i) {
      csv += std::to_string(r + 1) + ',' + detail::format_number(p.q_star) + ',' + detail::format_number(a[i]) + ',' +
             detail::format_number(c[i]) + ',' + detail::format_number(p.value + p.slope * (a[i] - alpha_deg) * deg) +
             '\n';
    }
  }
  std::ostringstream gp;
  gp << preamble(stem, "CPRM " + std::string(coefficient) + "(alpha) with tangents at the target (paper Fig. 4.10)");
  std::string title = std::string(coefficient) + "(alpha) of CPRM, target " + detail::format_number(alpha_deg) + " deg";
  if (points.size() >= 2 && points[0].q_star != points[1].q_star) {
    title += ", Eq. 3.13: " + short_number(cprm_damping(points[0], points[1]));
  }
  gp << "set xlabel 'alpha [deg]'\nset ylabel " << gp_string(coefficient) << "\n";
  gp << "set title " << gp_string(title) << " noenhanced\n";
  gp << "set arrow from " << alpha_deg << ", graph 0 to " << alpha_deg << ", graph 1 nohead dt 3\n";
  gp << "plot \\\n";
  const std::string data = gp_string(with_suffix(stem, ".csv").filename().string());
  for (std::size_t r = 0; r < points.size(); ++r) {
    const std::string q = "q* = " + detail::format_number(points[r].q_star);
    gp << "  " << data << " skip 1 using 3:(column(1) == " << r + 1 << " ? column(4) : NaN) with lines lw 2 lc " << r + 1
       << " title " << gp_string(q) << ", \\\n";
    gp << "  " << data << " skip 1 using 3:(column(1) == " << r + 1 << " ? column(5) : NaN) with lines dt 2 lc " << r + 1
       << " title " << gp_string("tangent, " + q) << (r + 1 < points.size() ? ", \\\n" : "\n");
  }
  return detail::emit_plot(stem, csv, gp.str(), png);
}

std::vector<fs::path> plot_crrm(const fs::path& stem, std::span<const LoadHistory> runs, std::string_view coefficient,
                                const RollOptions& options, bool png) {
  if (runs.empty()) throw InputError("CRRM plot: no runs");
  // The averages and Clp as the derivation takes them: Eq. 3.16 from the first two runs,
  // Eq. 3.17 from one.
  std::vector<RollAverage> averages;
  double c_lo = std::numeric_limits<double>::infinity(), c_hi = -c_lo;
  std::string csv = "run,p_star,phi_deg," + detail::csv_field(coefficient) + ",in_window\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RollAverage a = roll_average(runs[r], coefficient, options);
    averages.push_back(a);
    const double lo = std::min(a.phi_begin_deg, a.phi_end_deg), hi = std::max(a.phi_begin_deg, a.phi_end_deg);
    const auto& phi = runs[r].column("phi_deg");
    const auto& c = runs[r].column(coefficient);
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const bool in_window = phi[i] >= lo - 1e-9 && phi[i] <= hi + 1e-9;
      csv += std::to_string(r + 1) + ',' + detail::format_number(a.p_star) + ',' + detail::format_number(phi[i]) + ',' +
             detail::format_number(c[i]) + ',' + (in_window ? "1" : "0") + '\n';
      c_lo = std::min(c_lo, c[i]);
      c_hi = std::max(c_hi, c[i]);
    }
  }
  const bool two = averages.size() >= 2;
  const double clp = two ? crrm_damping(averages[0], averages[1]) : crrm_damping(averages[0]);
  const double c0 = two ? averages[0].mean - clp * averages[0].p_star : 0.0;  // Cl0 = 0 by roll symmetry (Eq. 3.17)
  double p_lo = 0.0, p_hi = 0.0;
  for (const auto& a : averages) p_lo = std::min(p_lo, a.p_star), p_hi = std::max(p_hi, a.p_star);

  std::string rates;
  for (std::size_t r = 0; r < averages.size() && r < 2; ++r) rates += (r ? ", " : "") + short_number(averages[r].p_star);
  const std::string c(coefficient);
  std::ostringstream gp;
  gp << preamble(stem, "Roll damping of a CRRM motion: " + c + "(phi) and its averages against p* (paper Eqs. 3.16, 3.17)");
  gp << "set terminal pngcairo size 1200,600 enhanced font ',11'\nset output outfile\n"
     << "set key below left Left reverse noenhanced\n";
  gp << "$averages << EOD\n";
  for (std::size_t r = 0; r < averages.size(); ++r)
    gp << r + 1 << ',' << detail::format_number(averages[r].p_star) << ',' << detail::format_number(averages[r].mean) << '\n';
  gp << "EOD\n";
  gp << "set multiplot layout 1,2 title "
     << gp_string(c + "p = " + short_number(clp) + " [1/rad of p* = pD/(2V)], " +
                  (two ? "Eq. 3.16 from p* = " : "Eq. 3.17 from p* = ") + rates)
     << " noenhanced\n";
  const std::string data = gp_string(with_suffix(stem, ".csv").filename().string());
  gp << "set title 'each run, and its average over the window' noenhanced\n";
  // A rotating-frame run is flat: give the axis a height gnuplot's autoscale would not.
  const double pad = std::max({0.1 * (c_hi - c_lo), 0.02 * std::max(std::abs(c_lo), std::abs(c_hi)), 1e-12});
  gp << "set yrange [" << detail::format_number(c_lo - pad) << ":" << detail::format_number(c_hi + pad) << "]\n";
  gp << "set xlabel 'roll angle phi [deg]'\nset ylabel " << gp_string(c + " [1]") << " noenhanced\nplot \\\n";
  for (std::size_t r = 0; r < averages.size(); ++r) {
    const std::string run = std::to_string(r + 1);
    const std::string label = "p* = " + short_number(averages[r].p_star);
    gp << "  " << data << " skip 1 using 3:(column(1) == " << run << " ? column(4) : NaN) with lines lw 2 lc " << run
       << " title " << gp_string(label) << ", \\\n";
    gp << "  " << data << " skip 1 using 3:(column(1) == " << run << " && column(5) == 1 ? "
       << detail::format_number(averages[r].mean) << " : NaN) with lines dt 2 lw 2 lc " << run << " title "
       << gp_string("average " + short_number(averages[r].mean) + ", " + label)
       << (r + 1 < averages.size() ? ", \\\n" : "\n");
  }
  gp << "set title " << gp_string("averages against p*: the line " + short_number(c0) + " + " + c + "p p*") << " noenhanced\n";
  const double margin = 0.15 * (p_hi - p_lo);
  gp << "set autoscale y\nset xrange [" << detail::format_number(p_lo - margin) << ":" << detail::format_number(p_hi + margin) << "]\n";
  gp << "set xlabel 'p* = pD/(2V)'\nset ylabel " << gp_string("average " + c + " [1]") << " noenhanced\n";
  gp << "clp_line(p) = " << detail::format_number(c0) << " + " << detail::format_number(clp) << " * p\n";
  gp << "plot $averages using 2:3 with points pt 7 ps 1.5 lc rgb '#000000' title 'averages', \\\n"
     << "  clp_line(x) with lines lw 2 lc rgb '#b05000' title "
     << gp_string(c + "p " + short_number(clp) + " 1/rad") << "\n";
  gp << "unset multiplot\n";
  return detail::emit_plot(stem, csv, gp.str(), png);
}

namespace {

struct Series {
  std::string label;
  bool ours = false;  // a line through our values; references are points
  std::vector<std::pair<double, double>> points;
};

/// Curves y(x): <stem>.csv (series, x, value, label), .gp, .png.
std::vector<fs::path> plot_lines(const fs::path& stem, const std::string& what, const std::string& xlabel,
                                 const std::string& ylabel, std::vector<Series> series, bool png) {
  if (series.empty()) throw InputError("plot " + stem.string() + ": nothing to plot");
  std::string csv = "series," + xlabel + ",value,label\n";  // label last: gnuplot splits on every comma
  std::ostringstream gp;
  gp << preamble(stem, what);
  gp << "set terminal pngcairo size 1000,820 enhanced font ',11'\nset output outfile\n";
  gp << "set xlabel " << gp_string(xlabel) << " noenhanced\nset ylabel " << gp_string(ylabel) << " noenhanced\n";
  gp << "set key below left Left reverse noenhanced\n";
  gp << "plot \\\n";
  const std::string data = gp_string(with_suffix(stem, ".csv").filename().string());
  for (std::size_t i = 0; i < series.size(); ++i) {
    auto& s = series[i];
    const std::size_t index = i + 1;
    std::sort(s.points.begin(), s.points.end());
    for (const auto& [x, v] : s.points) {
      csv += std::to_string(index) + ',' + detail::format_number(x) + ',' + detail::format_number(v) + ',' +
             detail::csv_field(s.label) + '\n';
    }
    gp << "  " << data << " skip 1 using 2:(column(1) == " << index << " ? column(3) : NaN) "
       << (s.ours ? "with linespoints lw 2 pt 7 ps 1.3" : "with points pt " + std::to_string(4 + index % 8))
       << " title " << gp_string(s.label) << (index < series.size() ? ", \\\n" : "\n");
  }
  return detail::emit_plot(stem, csv, gp.str(), png);
}

}  // namespace

std::vector<fs::path> plot_vs_mach(const fs::path& stem, std::span<const DerivativeRow> rows, Quantity quantity,
                                   std::span<const ReferencePoint> references, bool png) {
  // Ours by (method, CG), references by (source, table, kind, CG); ours first.
  std::map<std::string, Series> by_key;
  for (const auto& r : rows) {
    if (r.quantity != quantity) continue;
    const std::string label = "dynstab " + std::string(to_string(r.method)) + " (CG " + detail::format_number(r.cg_xD) + " D)";
    auto& s = by_key["0" + label];
    s.label = label;
    s.ours = true;
    s.points.push_back({r.mach, r.value});
  }
  for (const auto& r : references) {
    if (r.quantity != quantity) continue;
    const std::string label = detail::reference_label(r);
    auto& s = by_key["1" + label];
    s.label = label;
    s.points.push_back({r.mach, r.value});
  }
  std::vector<Series> series;
  for (auto& [key, s] : by_key) series.push_back(std::move(s));
  if (series.empty()) throw InputError("plot of " + std::string(to_string(quantity)) + " vs Mach: nothing to plot");
  return plot_lines(stem, std::string(to_string(quantity)) + " against Mach, with the references of data/reference/",
                    "mach", std::string(to_string(quantity)), std::move(series), png);
}

std::vector<fs::path> plot_vs_cg(const fs::path& stem, Quantity quantity, std::span<const CgPoint> points, bool png) {
  std::vector<Series> series;
  for (const auto& p : points) {
    auto it = std::find_if(series.begin(), series.end(), [&](const Series& s) { return s.label == p.series; });
    if (it == series.end()) {
      series.push_back({p.series, true, {}});
      it = series.end() - 1;
    }
    it->points.push_back({p.cg_xD, p.value});
  }
  return plot_lines(stem, std::string(to_string(quantity)) + " against the CG station (paper Fig. 4.20)", "cg_xD",
                    std::string(to_string(quantity)), std::move(series), png);
}

std::vector<fs::path> plot_convergence(const fs::path& stem, const fs::path& residuals_csv, const std::string& title,
                                       bool png) {
  // Read and checked by the contract's one reader; the plot's data is the file's own text.
  const std::string csv = read_file(residuals_csv);
  const io::ResidualHistory history = io::parse_residual_history(csv, residuals_csv.string());
  if (history.rows.empty()) throw InputError(residuals_csv.string() + ": no iteration to plot");
  // The load change is empty until the convergence window is full: a short run has none,
  // and gnuplot refuses an axis without any point.
  const bool any_load_change = std::any_of(history.rows.begin(), history.rows.end(),
                                           [](const io::ResidualRow& r) { return r.load_change.has_value(); });
  const std::string data = gp_string(with_suffix(stem, ".csv").filename().string());
  std::ostringstream gp;
  gp << preamble(stem, "Convergence: residuals per equation and the load change");
  gp << "set title " << gp_string(title) << " noenhanced\n";
  gp << "set xlabel 'iteration'\nset ylabel 'L2 residual / largest of the first five iterations'\n";
  gp << "set logscale y\nset format y '10^{%L}'\nset key below\n";
  if (any_load_change)
    gp << "set y2label 'largest load-coefficient change over the window'\nset logscale y2\nset format y2 '10^{%L}'\n"
          "set ytics nomirror\nset y2tics\n";
  // Each column's normaliser: its largest value over the first five rows (1 when the
  // column is empty).
  const char* names[] = {"density", "x_momentum", "y_momentum", "z_momentum", "energy"};
  for (int c = 0; c < 5; ++c) {
    gp << "r" << c << " = 1.0\nstats " << data << " skip 1 every ::0::4 using " << c + 2 << " name 'S" << c
       << "' nooutput\nif (exists('S" << c << "_max') && S" << c << "_max > 0) r" << c << " = S" << c << "_max\n";
  }
  gp << "plot \\\n";
  for (int c = 0; c < 5; ++c)
    gp << "  " << data << " skip 1 using 1:(column(" << c + 2 << ")/r" << c << ") with lines lw 2 title '" << names[c]
       << "'" << (c < 4 || any_load_change ? ", \\\n" : "\n");
  if (any_load_change)
    gp << "  " << data << " skip 1 using 1:8 axes x1y2 with lines lw 1 dt 2 lc 'black' title 'load change (right)'\n";
  return detail::emit_plot(stem, csv, gp.str(), png);
}

}  // namespace dynstab::postproc
