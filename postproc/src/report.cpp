// Rows of the derivative table from fitted results, and per-component shares (Fig. 4.20).
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {

DerivativeRow make_row(const RunInfo& run, Quantity quantity, Method method, double value) {
  DerivativeRow r;
  r.case_name = run.case_name;
  r.mach = run.mach;
  r.alpha_deg = run.alpha_deg;
  r.cg_xD = run.cg_xD;
  r.quantity = quantity;
  r.method = method;
  r.value = value;
  r.mesh_level = run.mesh_level;
  r.cells = run.cells;
  r.wall_s = run.wall_s;
  r.converged = run.converged;
  return r;
}

std::vector<DerivativeRow> harmonic_rows(const RunInfo& run, const HarmonicResult& cm, const HarmonicResult& cn) {
  std::vector<DerivativeRow> rows;
  for (auto method : {Method::harmonic_lsq, Method::harmonic_fourier}) {
    const bool lsq = method == Method::harmonic_lsq;
    const auto& m = lsq ? cm.all.lsq : cm.all.fourier;
    const auto& n = lsq ? cn.all.lsq : cn.all.fourier;
    rows.push_back(make_row(run, Quantity::Cm_alpha, method, m.static_derivative));
    rows.push_back(make_row(run, Quantity::CN_alpha, method, n.static_derivative));
    rows.push_back(make_row(run, Quantity::Cmq_plus_Cmalphadot, method, m.damping));
    rows.push_back(make_row(run, Quantity::CNq_plus_CNalphadot, method, n.damping));
  }
  return rows;
}

PitchDerivatives pitch_derivatives(const HarmonicResult& cm, const HarmonicResult& cn, double x_ref, Method method) {
  if (method != Method::harmonic_lsq && method != Method::harmonic_fourier) {
    throw InputError("pitch_derivatives: method must be harmonic_lsq or harmonic_fourier");
  }
  const bool lsq = method == Method::harmonic_lsq;
  const auto& m = lsq ? cm.all.lsq : cm.all.fourier;
  const auto& n = lsq ? cn.all.lsq : cn.all.fourier;
  return {x_ref, n.static_derivative, m.static_derivative, n.damping, m.damping};
}

namespace {

/// "Cm" for the total, "<group>.Cm" for a group.
std::string column_of(const std::string& component, std::string_view coefficient) {
  return component == "total" ? std::string(coefficient) : loads::patch_column(component, coefficient);
}

std::vector<std::string> names_of(const std::vector<ComponentGroup>& groups) {
  std::vector<std::string> out = {"total"};
  for (const auto& g : groups) out.push_back(g.name);
  return out;
}

}  // namespace

std::vector<ComponentValue> harmonic_components(const LoadHistory& history, const std::vector<ComponentGroup>& groups,
                                                const HarmonicMotion& motion, const HarmonicOptions& options) {
  const LoadHistory h = with_components(history, groups);
  std::vector<ComponentValue> out;
  for (const auto& name : names_of(groups)) {
    const auto cm = fit_harmonic(h, column_of(name, "Cm"), motion, options);
    const auto cn = fit_harmonic(h, column_of(name, "CN"), motion, options);
    for (auto method : {Method::harmonic_lsq, Method::harmonic_fourier}) {
      const auto d = pitch_derivatives(cm, cn, 0.0, method);
      out.push_back({name, Quantity::Cm_alpha, method, d.Cm_alpha});
      out.push_back({name, Quantity::CN_alpha, method, d.CN_alpha});
      out.push_back({name, Quantity::Cmq_plus_Cmalphadot, method, d.Cm_damping});
    }
  }
  return out;
}

std::vector<ComponentValue> cprm_components(const LoadHistory& run1, const LoadHistory& run2,
                                            const std::vector<ComponentGroup>& groups, double alpha_deg,
                                            const CprmOptions& options) {
  const LoadHistory h1 = with_components(run1, groups), h2 = with_components(run2, groups);
  std::vector<ComponentValue> out;
  for (const auto& name : names_of(groups)) {
    const auto col = column_of(name, "Cm");
    const double v = cprm_damping(cprm_point(h1, col, alpha_deg, options), cprm_point(h2, col, alpha_deg, options));
    out.push_back({name, Quantity::Cmq_plus_Cmalphadot, Method::cprm, v});
  }
  return out;
}

std::vector<ComponentValue> crrm_components(const LoadHistory& run1, const LoadHistory* run2,
                                            const std::vector<ComponentGroup>& groups, const RollOptions& options) {
  const LoadHistory h1 = with_components(run1, groups);
  const LoadHistory h2 = run2 ? with_components(*run2, groups) : LoadHistory{};
  std::vector<ComponentValue> out;
  for (const auto& name : names_of(groups)) {
    const auto col = column_of(name, "Cl");
    const auto a1 = roll_average(h1, col, options);
    const double v = run2 ? crrm_damping(a1, roll_average(h2, col, options)) : crrm_damping(a1);
    out.push_back({name, Quantity::Clp, Method::crrm, v});
  }
  return out;
}

std::string format_components_csv(const RunInfo& run, std::span<const ComponentValue> values) {
  std::string out = "case,mach,alpha_deg,cg_xD,component,quantity,method,value\n";
  for (const auto& v : values) {
    out += detail::csv_field(run.case_name) + ',' + detail::format_number(run.mach) + ',' +
           detail::format_number(run.alpha_deg) + ',' + detail::format_number(run.cg_xD) + ',' +
           detail::csv_field(v.component) + ',' + std::string(to_string(v.quantity)) + ',' +
           std::string(to_string(v.method)) + ',' + detail::format_number(v.value) + '\n';
  }
  return out;
}

void write_components(const std::filesystem::path& folder, const RunInfo& run, std::span<const ComponentValue> values) {
  write_file_atomic(folder / "derivative_components.csv", format_components_csv(run, values));
}

}  // namespace dynstab::postproc
