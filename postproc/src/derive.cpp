// The derive stage: every method of this library applied to the runs of one case, written
// as the tidy table, per-component shares, CG transfer, per-period values and plots.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {
namespace fs = std::filesystem;

namespace {

// Keys of earlier versions: refused, naming their new place.
std::vector<RenamedKey> renamed_derive_keys() {
  std::vector<RenamedKey> out = moved_into("harmonic", {"skip_periods", "max_periods"});
  for (const auto& moved :
       {moved_into("cprm", {{"cprm_alpha_deg", "alpha_deg"}, {"tangent_half_width_deg", "tangent_half_width_deg"},
                            {"cprm_smooth", "smooth"}}),
        moved_into("roll", {{"roll_window", "window"}, {"roll_skip_periods", "skip_periods"}, {"roll_skip_deg", "skip_deg"}})})
    out.insert(out.end(), moved.begin(), moved.end());
  return out;
}

}  // namespace

const KeyTable<DeriveConfig>& derive_keys() {
  using K = Key<DeriveConfig>;
  const std::vector<std::pair<std::string, RollWindow>> windows = {{"fin_passages", RollWindow::fin_passages},
                                                                  {"revolutions", RollWindow::revolutions},
                                                                  {"after_angle", RollWindow::after_angle}};
  static const KeyTable<DeriveConfig> table{
      "derive",
      {
          // Period counts up to 100, the most a harmonic motion runs ([motion] periods).
          K::integer<int>("harmonic.skip_periods", [](DeriveConfig& c) -> int& { return c.harmonic.skip_periods; })
              .range(Bounds::closed(0, 100))
              .describe("harmonic pitch: whole periods dropped at the start (the start-up transient) before the "
                        "fit (paper Eq. 3.9)"),
          K::integer<int>("harmonic.max_periods", [](DeriveConfig& c) -> int& { return c.harmonic.max_periods; })
              .range(Bounds::closed(0, 100))
              .describe("use at most this many periods after the skipped ones (0: all)"),
          K::number("cprm.alpha_deg", &DeriveConfig::cprm_alpha_deg).range(Bounds::closed(-90.0, 90.0))
              .shown_default("the runs' end").unit("deg").hash_name("cprm_alpha_deg")
              .hash_text([](const DeriveConfig& c) {
                return std::isnan(c.cprm_alpha_deg) ? std::string("end") : detail::format_number(c.cprm_alpha_deg);
              })
              .describe("CPRM: the α the derivative is read at (paper Table 4.5)"),
          // The tangent to Cm(α) is fitted over ± this about the reading angle; a CPRM
          // travels a few degrees, so a half-width of a degree already spans a good part of
          // it, and under 0.001° holds no more than a sample or two.
          K::number("cprm.tangent_half_width_deg",
                    [](DeriveConfig& c) -> double& { return c.cprm.tangent_half_width_deg; })
              .range(Bounds::closed(1e-3, 10.0))
              .recommend(Recommended::at_most(
                  1.0, "the tangent spans much of a few-degree CPRM travel: Cm(alpha) is not straight over it"))
              .unit("deg")
              .hash_name("tangent_half_width_deg")
              .describe("half-width of the tangent fit to Cm(α) about the reading angle (Eqs. 3.10–3.13)"),
          K::boolean("cprm.smooth", [](DeriveConfig& c) -> bool& { return c.cprm.smooth; }).hash_name("cprm_smooth")
              .describe("read C from the tangent line (noisy histories), not the two samples"),
          K::choice_text(
              "roll.window", {"auto", "fin_passages", "revolutions", "after_angle"},
              [](const DeriveConfig& c) { return c.roll_auto ? std::string("auto") : std::string(to_string(c.roll.window)); },
              [windows](DeriveConfig& c, const std::string& w) {
                c.roll_auto = w == "auto";
                c.roll.window = RollWindow::fin_passages;
                for (const auto& [name, window] : windows)
                  if (name == w) c.roll.window = window;
              })
              .hash_name("roll_window")
              .describe("CRRM: the part of the run C̄l is averaged over (Eq. 3.17): whole fin passages or "
                        "revolutions after the skipped ones, or everything after `roll.skip_deg`; \"auto\": whole "
                        "fin passages when the run has enough, else after_angle"),
          // A roll runs at most 10 revolutions ([motion] roll_angle_deg <= 3600): as many
          // passages of 16 fins are 160.
          K::integer<int>("roll.skip_periods", [](DeriveConfig& c) -> int& { return c.roll.skip_periods; })
              .range(Bounds::closed(0, 160)).hash_name("roll_skip_periods")
              .describe("fin passages or revolutions dropped at the start (the transient)"),
          K::number("roll.skip_deg", [](DeriveConfig& c) -> double& { return c.roll.skip_deg; })
              .range(Bounds::closed(0.0, 3600.0)).unit("deg").hash_name("roll_skip_deg")
              .describe("after_angle: the degrees of roll dropped at the start"),
          K::integer("static_last_rows", &DeriveConfig::static_last_rows).range(Bounds::closed(1, 1000000))
              .describe("rows of the steady `forces.csv` averaged for the static coefficients"),
          // Moment reference stations from the nose tip, on a body of at most 100 D.
          K::numbers("cg_stations", [](DeriveConfig& c) -> std::vector<double>& { return c.cg_stations; })
              .range(Bounds::closed(0.0, 100.0)).unit("D")
              .describe("CG stations to transfer the derivatives to (`derivatives_cg.csv`, paper Eq. 4.1)"),
          K::boolean("components", &DeriveConfig::components)
              .describe("per-component shares (body, each fin; paper Fig. 4.20)"),
          K::boolean("plots", &DeriveConfig::plots).describe("PNGs (gnuplot); the CSV and the plot scripts always"),
      },
      HashForm{"", ";", false, "1", "0"},
      renamed_derive_keys()};
  return table;
}

DeriveConfig DeriveConfig::from_section(Section s) { return read_config(s, derive_keys()); }

std::string DeriveConfig::canonical() const { return canonical_text(derive_keys(), *this); }

namespace {

/// The pitch derivatives (LSQ) of one component ("total" or a group of `with`, a history
/// with_components) of a harmonic run, about x_ref.
PitchDerivatives component_pitch_derivatives(const LoadHistory& with, const std::string& component,
                                             const HarmonicMotion& motion, const HarmonicOptions& options,
                                             double x_ref) {
  const std::string pre = component == "total" ? "" : component + ".";
  return pitch_derivatives(fit_harmonic(with, pre + "Cm", motion, options), fit_harmonic(with, pre + "CN", motion, options),
                           x_ref, Method::harmonic_lsq);
}

/// The case column: the case, with the motion's name when a case has several of a kind.
RunInfo info_for(const RunInfo& run, const std::string& name, std::size_t n_of_kind, double wall_s, bool converged) {
  RunInfo r = run;
  if (n_of_kind > 1) r.case_name += "/" + name;
  r.wall_s = wall_s;
  r.converged = converged;
  return r;
}

/// Per-period (and all-period) values of the Cm and CN fits, one row each.
std::string periods_csv(const std::string& motion, const HarmonicResult& cm, const HarmonicResult& cn) {
  std::string out =
      "motion,coefficient,period,t_begin,t_end,n_samples,mean_lsq,static_lsq,damping_lsq,mean_fourier,static_fourier,"
      "damping_fourier,rms_residual\n";
  for (const HarmonicResult* r : {&cm, &cn}) {
    auto row = [&](const std::string& period, const HarmonicWindow& w) {
      out += detail::csv_field(motion) + ',' + r->coefficient + ',' + period + ',' + detail::format_number(w.t_begin) +
             ',' + detail::format_number(w.t_end) + ',' + std::to_string(w.n_samples) + ',' +
             detail::format_number(w.lsq.mean) + ',' + detail::format_number(w.lsq.static_derivative) + ',' +
             detail::format_number(w.lsq.damping) + ',' + detail::format_number(w.fourier.mean) + ',' +
             detail::format_number(w.fourier.static_derivative) + ',' + detail::format_number(w.fourier.damping) +
             ',' + detail::format_number(w.rms_residual) + '\n';
    };
    for (const auto& w : r->periods) row(std::to_string(w.first_period + 1), w);
    row("all", r->all);
  }
  return out;
}

template <class F>
auto naming(const std::string& what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  } catch (const CheckError& e) {
    throw CheckError(what + ": " + e.what());
  }
}

}  // namespace

DeriveResult derive(const DeriveInputs& in, const DeriveConfig& config, const fs::path& folder) {
  DeriveResult res;
  auto add_files = [&](const std::vector<fs::path>& f) { res.files.insert(res.files.end(), f.begin(), f.end()); };
  auto write = [&](const fs::path& path, const std::string& text) {
    write_file_atomic(path, text);
    res.files.push_back(path);
  };
  std::vector<CgPoint> cg_points;  // damping of each component against the CG (Fig. 4.20)

  // 1. Static coefficients of the steady run.
  if (in.steady) {
    const RunInfo info = info_for(in.run, "steady", 1, in.steady_wall_s, in.steady_converged);
    naming("steady run", [&] {
      const std::pair<Quantity, const char*> statics[] = {{Quantity::CA, "CA"}, {Quantity::CN, "CN"}, {Quantity::Cm, "Cm"}};
      Coefficients c;
      c.CA = static_value(*in.steady, "CA", config.static_last_rows);
      c.CN = static_value(*in.steady, "CN", config.static_last_rows);
      c.Cm = static_value(*in.steady, "Cm", config.static_last_rows);
      // A steady run about another CG: the rigid moment transfer is exact.
      if (in.steady_about_transfer_cg) c = transfer_static(c, in.transfer_from_cg, in.run.cg_xD);
      const double values[] = {c.CA, c.CN, c.Cm};
      for (std::size_t k = 0; k < 3; ++k) res.rows.push_back(make_row(info, statics[k].first, Method::static_run, values[k]));
      return 0;
    });
  }

  // 2. Harmonic pitch: Cm and CN by LSQ and Fourier, per period, loops, components, CG.
  for (const auto& h : in.harmonic) {
    const RunInfo info = info_for(in.run, h.name, in.harmonic.size(), h.wall_s, h.converged);
    naming("harmonic motion '" + h.name + "'", [&] {
      const auto cm = fit_harmonic(h.history, "Cm", h.motion, config.harmonic);
      const auto cn = fit_harmonic(h.history, "CN", h.motion, config.harmonic);
      const auto rows = harmonic_rows(info, cm, cn);
      res.rows.insert(res.rows.end(), rows.begin(), rows.end());
      write(folder / (h.name + "_periods.csv"), periods_csv(h.name, cm, cn));
      // The loop's reference slope: the reference the table gives the Cm_alpha row.
      const auto cm_alpha = std::find_if(rows.begin(), rows.end(), [](const DerivativeRow& r) {
        return r.quantity == Quantity::Cm_alpha && r.method == Method::harmonic_lsq;
      });
      add_files(plot_hysteresis(folder / (h.name + "_hysteresis_Cm"), h.history, "Cm", h.motion, config.harmonic,
                                config.plots, nearest_reference(*cm_alpha, in.references)));

      // CG transfer of the total (one run about the case's CG; transfer.cpp).
      for (auto method : {Method::harmonic_lsq, Method::harmonic_fourier}) {
        const auto about = pitch_derivatives(cm, cn, in.run.cg_xD, method);
        for (double x : config.cg_stations) {
          const auto moved = transfer_pitch(about, x);
          RunInfo at = info;
          at.cg_xD = x;
          res.transferred.push_back(make_row(at, Quantity::Cm_alpha, method, moved.Cm_alpha));
          res.transferred.push_back(make_row(at, Quantity::CN_alpha, method, moved.CN_alpha));
          res.transferred.push_back(make_row(at, Quantity::Cmq_plus_Cmalphadot, method, moved.Cm_damping));
          res.transferred.push_back(make_row(at, Quantity::CNq_plus_CNalphadot, method, moved.CN_damping));
        }
      }

      // Components, and their damping against the CG.
      const auto families = h.history.families();
      if (config.components && !families.empty()) {
        const auto groups = default_components(families);
        auto shares = harmonic_components(h.history, groups, h.motion, config.harmonic);
        for (auto& v : shares) {
          if (in.harmonic.size() > 1) v.component = h.name + "/" + v.component;
        }
        res.components.insert(res.components.end(), shares.begin(), shares.end());
        if (!config.cg_stations.empty()) {
          const LoadHistory with = with_components(h.history, groups);
          std::vector<std::string> names = {"total"};
          for (const auto& g : groups) names.push_back(g.name);
          std::vector<double> stations = config.cg_stations;
          stations.push_back(in.run.cg_xD);
          std::sort(stations.begin(), stations.end());
          stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
          for (const auto& name : names) {
            const auto about = component_pitch_derivatives(with, name, h.motion, config.harmonic, in.run.cg_xD);
            for (double x : stations) {
              cg_points.push_back({name + (in.harmonic.size() > 1 ? " (" + h.name + ")" : ""), x,
                                   transfer_pitch(about, x).Cm_damping});
            }
          }
        }
      }
      return 0;
    });
  }

  // 3. CPRM: Eq. 3.13 at the target α (two runs), or one run against the steady Cm.
  for (const auto& c : in.cprm) {
    const RunInfo info = info_for(in.run, c.name, in.cprm.size(), c.wall_s, c.converged);
    naming("CPRM motion '" + c.name + "'", [&] {
      if (c.runs.empty()) throw InputError("no runs");
      const double target =
          std::isnan(config.cprm_alpha_deg) ? c.runs.front().column("alpha_deg").back() : config.cprm_alpha_deg;
      double damping = 0.0;
      if (c.runs.size() >= 2) {
        damping = cprm_damping(cprm_point(c.runs[0], "Cm", target, config.cprm),
                               cprm_point(c.runs[1], "Cm", target, config.cprm));
        const auto families = c.runs[0].families();
        if (config.components && !families.empty()) {
          auto shares = cprm_components(c.runs[0], c.runs[1], default_components(families), target, config.cprm);
          for (auto& v : shares) {
            if (in.cprm.size() > 1) v.component = c.name + "/" + v.component;
          }
          res.components.insert(res.components.end(), shares.begin(), shares.end());
        }
      } else if (in.steady) {
        const StaticCurve st{{static_value(*in.steady, "alpha_deg", config.static_last_rows)},
                             {static_value(*in.steady, "Cm", config.static_last_rows)}};
        damping = cprm_damping(cprm_point(c.runs[0], "Cm", target, config.cprm), st);
      } else {
        throw InputError("one run and no steady run: Eq. 3.13 needs two rates or a static Cm at the target");
      }
      res.rows.push_back(make_row(info, Quantity::Cmq_plus_Cmalphadot, Method::cprm, damping));
      add_files(plot_cprm(folder / (c.name + "_Cm"), c.runs, "Cm", target, config.cprm, config.plots));
      return 0;
    });
  }

  // 4. CRRM: Eq. 3.16 (two rates) or 3.17 (one).
  for (const auto& c : in.crrm) {
    const RunInfo info = info_for(in.run, c.name, in.crrm.size(), c.wall_s, c.converged);
    naming("CRRM motion '" + c.name + "'", [&] {
      if (c.runs.empty()) throw InputError("no runs");
      RollOptions o = config.roll;
      o.n_fins = std::max(1, in.n_fins);
      if (config.roll_auto) {
        // Whole fin passages when every run has enough of them, else after an angle.
        o.window = RollWindow::fin_passages;
        for (const auto& r : c.runs) {
          const auto& phi = r.column("phi_deg");
          const double travel = std::abs(phi.back() - phi.front());
          if (in.n_fins < 1 || travel < (o.skip_periods + 1) * 360.0 / o.n_fins - 1e-9) o.window = RollWindow::after_angle;
        }
      }
      const auto a1 = roll_average(c.runs[0], "Cl", o);
      const double clp = c.runs.size() >= 2 ? crrm_damping(a1, roll_average(c.runs[1], "Cl", o)) : crrm_damping(a1);
      res.rows.push_back(make_row(info, Quantity::Clp, Method::crrm, clp));
      add_files(plot_crrm(folder / (c.name + "_Cl"), c.runs, "Cl", o, config.plots));
      const auto families = c.runs[0].families();
      if (config.components && !families.empty()) {
        auto shares = crrm_components(c.runs[0], c.runs.size() >= 2 ? &c.runs[1] : nullptr,
                                      default_components(families), o);
        for (auto& v : shares) {
          if (in.crrm.size() > 1) v.component = c.name + "/" + v.component;
        }
        res.components.insert(res.components.end(), shares.begin(), shares.end());
      }
      return 0;
    });
  }

  // 5. Harmonic runs about another CG, moved here (Eqs. 3.3 and 3.11 about two points).
  for (const auto& h : in.transfer_harmonic) {
    const RunInfo info = info_for(in.run, h.name, in.transfer_harmonic.size(), h.wall_s, h.converged);
    naming("harmonic motion '" + h.name + "' about CG " + detail::format_number(in.transfer_from_cg), [&] {
      const auto cm = fit_harmonic(h.history, "Cm", h.motion, config.harmonic);
      const auto cn = fit_harmonic(h.history, "CN", h.motion, config.harmonic);
      const auto moved = transfer_pitch(pitch_derivatives(cm, cn, in.transfer_from_cg, Method::harmonic_lsq), in.run.cg_xD);
      res.rows.push_back(make_row(info, Quantity::Cm_alpha, Method::cg_transfer, moved.Cm_alpha));
      res.rows.push_back(make_row(info, Quantity::CN_alpha, Method::cg_transfer, moved.CN_alpha));
      res.rows.push_back(make_row(info, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer, moved.Cm_damping));
      res.rows.push_back(make_row(info, Quantity::CNq_plus_CNalphadot, Method::cg_transfer, moved.CN_damping));
      // The fins' and body's shares, moved the same way (the loads are sums over the patches,
      // so each group's derivatives transfer as the total's do; Fig. 4.20).
      const auto families = h.history.families();
      if (config.components && !families.empty()) {
        const auto groups = default_components(families);
        const LoadHistory with = with_components(h.history, groups);
        for (const auto& g : groups) {
          const auto share = transfer_pitch(
              component_pitch_derivatives(with, g.name, h.motion, config.harmonic, in.transfer_from_cg), in.run.cg_xD);
          const std::string name = in.transfer_harmonic.size() > 1 ? h.name + "/" + g.name : g.name;
          res.components.push_back({name, Quantity::Cm_alpha, Method::cg_transfer, share.Cm_alpha});
          res.components.push_back({name, Quantity::CN_alpha, Method::cg_transfer, share.CN_alpha});
          res.components.push_back({name, Quantity::Cmq_plus_Cmalphadot, Method::cg_transfer, share.Cm_damping});
        }
      }
      return 0;
    });
  }

  // 6. Tables (each row beside its nearest published value) and the Fig. 4.20 plot.
  add_references(res.rows, in.references);
  add_references(res.transferred, in.references);
  if (!cg_points.empty()) add_files(plot_vs_cg(folder / "cg_components_damping", Quantity::Cmq_plus_Cmalphadot, cg_points, config.plots));
  if (!res.transferred.empty()) write(folder / "cg_transfer.csv", format_derivatives_csv(res.transferred));
  if (!res.components.empty()) {
    write_components(folder, in.run, res.components);
    res.files.push_back(folder / "derivative_components.csv");
  }
  write_derivatives(folder, res.rows);
  res.files.push_back(folder / "derivatives.csv");
  res.files.push_back(folder / "derivatives.json");
  return res;
}

std::string format_derivatives_text(std::span<const DerivativeRow> rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %-17s %14s %-6s %10s %6s %7s %6s %9s\n", "quantity", "method", "value", "unit",
                "reference", "mach", "alpha", "cg", "wall_s");
  out += line;
  for (const auto& r : rows) {
    char wall[32] = "-", reference[32] = "-";
    if (std::isfinite(r.wall_s)) std::snprintf(wall, sizeof wall, "%.1f", r.wall_s);
    if (std::isfinite(r.reference_value)) std::snprintf(reference, sizeof reference, "%.5g", r.reference_value);
    std::snprintf(line, sizeof line, "%-24s %-17s %14.6g %-6s %10s %6.3g %7.3g %6.3g %9s\n",
                  std::string(to_string(r.quantity)).c_str(), std::string(to_string(r.method)).c_str(), r.value,
                  std::string(unit_of(r.quantity)).c_str(), reference, r.mach, r.alpha_deg, r.cg_xD, wall);
    out += line;
  }
  return out;
}

std::vector<fs::path> plot_sweep(const fs::path& folder, std::span<const DerivativeRow> rows,
                                 std::span<const ReferencePoint> references, bool png) {
  std::vector<fs::path> files;
  for (auto q : {Quantity::CA, Quantity::CN, Quantity::Cm, Quantity::Cm_alpha, Quantity::CN_alpha,
                 Quantity::Cmq_plus_Cmalphadot, Quantity::CNq_plus_CNalphadot, Quantity::Clp}) {
    if (std::none_of(rows.begin(), rows.end(), [&](const DerivativeRow& r) { return r.quantity == q; })) continue;
    auto f = plot_vs_mach(folder / (std::string(to_string(q)) + "_vs_mach"), rows, q, references, png);
    files.insert(files.end(), f.begin(), f.end());
  }
  return files;
}

}  // namespace dynstab::postproc
