// The sweep summary (dynstab/sweep_summary.hpp): tidy table, Markdown, figures.
#include "dynstab/sweep_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/grid_convergence.hpp"
#include "signal.hpp"

namespace dynstab::postproc {
namespace fs = std::filesystem;
namespace {

using detail::csv_field;
using detail::gp_string;
using detail::format_number;
using detail::leading_number;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* mesh_key = "mesh.level";

std::string number_or_empty(double v) { return std::isfinite(v) ? format_number(v) : std::string(); }

/// "%.4g"-style text for the Markdown table.
std::string short_text(double v, const char* format = "%.5g") {
  if (!std::isfinite(v)) return "–";
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// The value of `key` for a member (nullptr if the member has no such key).
const SweptValue* value_of(const SummaryMember& m, const std::string& key) {
  for (const auto& v : m.values)
    if (v.key == key) return &v;
  return nullptr;
}

/// Members of one point of a mesh study: the same values of every other swept key.
std::string point_of(const SummaryMember& m) {
  std::string p;
  for (const auto& v : m.values)
    if (v.key != mesh_key) p += v.key + "=" + v.text + ";";
  return p;
}

/// Axis label of a swept key, with its unit.
std::string axis_label(const std::string& key) {
  if (key == "flow.mach") return "Mach number M";
  if (key == "flow.alpha_deg") return "angle of attack alpha [deg]";
  if (key == "geometry.cg_x") return "CG station x_cg [D from the nose tip]";
  if (key == mesh_key) return "mesh level";
  const std::string last = key.substr(key.rfind('.') + 1);
  if (last == "reduced_frequency") return "reduced frequency k = omega D/(2V)";
  if (last.ends_with("_deg")) return last.substr(0, last.size() - 4) + " [deg]";
  if (last == "rate") return key + " (q* = qD/(2V) or p* = pD/(2V))";
  return key;
}

std::string quantity_label(Quantity q) {
  switch (q) {
    case Quantity::CA: return "CA (axial force coefficient)";
    case Quantity::CN: return "CN (normal force coefficient)";
    case Quantity::Cm: return "Cm about the CG (pitching moment coefficient)";
    case Quantity::Cm_alpha: return "Cm_alpha about the CG [1/rad]";
    case Quantity::CN_alpha: return "CN_alpha [1/rad]";
    case Quantity::Cmq_plus_Cmalphadot: return "Cmq + Cm_alphadot about the CG [1/rad of q* = qD/(2V)]";
    case Quantity::Clp: return "Clp [1/rad of p* = pD/(2V)]";
    case Quantity::CNq_plus_CNalphadot: return "CNq + CN_alphadot about the CG [1/rad of q* = qD/(2V)]";
  }
  return std::string(to_string(q));
}


/// Error bars of a mesh study: for each point (the other keys' values), quantity and
/// method, the levels' values; the bar goes on the finest level's row.
void add_mesh_error_bars(const SweepSummary& s, std::vector<SummaryRow>& rows) {
  struct Level {
    int level;
    double cells;
    double value;
    std::size_t row;
  };
  std::map<std::string, std::vector<Level>> groups;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SummaryRow& r = rows[i];
    const SummaryMember& m = s.members[r.member];
    const SweptValue* level = value_of(m, mesh_key);
    if (!level || !std::isfinite(level->number) || !std::isfinite(r.row.value) || r.row.cells <= 0) continue;
    // Several motions of a kind in one member: the case column's "/<motion>" tells them apart.
    const std::size_t slash = r.row.case_name.find('/');
    const std::string motion = slash == std::string::npos ? "" : r.row.case_name.substr(slash);
    const std::string key = point_of(m) + motion + "|" + std::string(to_string(r.row.quantity)) + "|" +
                            std::string(to_string(r.row.method));
    groups[key].push_back({static_cast<int>(level->number), static_cast<double>(r.row.cells), r.row.value, i});
  }
  for (auto& [key, levels] : groups) {
    std::sort(levels.begin(), levels.end(), [](const Level& a, const Level& b) { return a.cells > b.cells; });
    if (levels.size() < 2) continue;
    SummaryRow& fine = rows[levels[0].row];
    try {
      if (levels.size() >= 3) {
        const GciResult g = grid_convergence_index({levels[0].cells, levels[0].value}, {levels[1].cells, levels[1].value},
                                                   {levels[2].cells, levels[2].value});
        const std::string span = "levels " + std::to_string(levels[2].level) + "-" + std::to_string(levels[1].level) +
                                 "-" + std::to_string(levels[0].level);
        if (g.asymptotic()) {
          fine.error_bar = g.error_band;
          fine.error_kind = "GCI " + span + " (p " + short_text(g.p, "%.2f") + ")";
        } else {
          fine.error_kind = g.status() + ", " + span;
        }
      } else {
        const LevelChange c = level_change({levels[0].cells, levels[0].value}, {levels[1].cells, levels[1].value});
        fine.error_bar = c.change;
        fine.error_kind = "change from level " + std::to_string(levels[1].level);
      }
    } catch (const InputError& e) {
      fine.error_kind = std::string("no error bar: ") + e.what();
    }
  }
}

}  // namespace

std::vector<SummaryRow> summary_rows(const SweepSummary& s, std::span<const ReferencePoint> references) {
  // Every (quantity, method) any member has, in first-seen order, for the gaps.
  std::vector<std::pair<Quantity, Method>> seen;
  for (const auto& m : s.members)
    for (const auto& r : m.rows)
      if (std::find(seen.begin(), seen.end(), std::make_pair(r.quantity, r.method)) == seen.end())
        seen.emplace_back(r.quantity, r.method);

  std::vector<SummaryRow> rows;
  for (std::size_t i = 0; i < s.members.size(); ++i) {
    const SummaryMember& m = s.members[i];
    if (m.rows.empty()) {
      for (const auto& [q, method] : seen) {
        SummaryRow r;
        r.member = i;
        r.row.case_name = m.name;
        r.row.mach = r.row.alpha_deg = r.row.cg_xD = nan;
        r.row.quantity = q;
        r.row.method = method;
        r.row.value = nan;
        r.unit = std::string(unit_of(q));
        rows.push_back(std::move(r));
      }
      continue;
    }
    for (const auto& d : m.rows) {
      SummaryRow r;
      r.member = i;
      r.row = d;
      r.unit = std::string(unit_of(d.quantity));
      if (const ReferencePoint* ref = nearest_reference(d, references)) {
        r.reference_value = ref->value;
        r.reference_source = reference_citation(*ref);
        if (ref->value != 0.0) r.difference_pct = 100.0 * (d.value - ref->value) / std::abs(ref->value);
      }
      rows.push_back(std::move(r));
    }
  }
  if (std::find(s.keys.begin(), s.keys.end(), mesh_key) != s.keys.end()) add_mesh_error_bars(s, rows);
  // A CG transfer beside a direct run about the same CG (the sweep's check of it).
  for (auto& r : rows) {
    if (r.row.method != Method::cg_transfer || !std::isfinite(r.row.value)) continue;
    for (const auto& d : rows)
      if (d.member == r.member && d.row.case_name == r.row.case_name && d.row.quantity == r.row.quantity &&
          d.row.method == Method::harmonic_lsq && std::isfinite(d.row.value)) {
        r.direct_value = d.row.value;
        if (d.row.value != 0.0) r.transfer_difference_pct = 100.0 * (r.row.value - d.row.value) / std::abs(d.row.value);
      }
  }
  return rows;
}

namespace {

std::string summary_csv(const SweepSummary& s, const std::vector<SummaryRow>& rows) {
  std::string out = "member";
  auto put = [&out](std::string_view field) {
    out += ',';
    out += field;
  };
  for (const auto& k : s.keys) put(csv_field(k));
  out += ",case,mach,alpha_deg,cg_xD,quantity,method,value,unit,mesh_level,cells,wall_s,error_bar,error_kind,"
         "reference_value,reference_source,difference_pct,direct_value,transfer_difference_pct,converged,status,member_wall_s,"
         "member_core_s,made_by\n";
  for (const auto& r : rows) {
    const SummaryMember& m = s.members[r.member];
    out += csv_field(m.name);
    for (const auto& k : s.keys) {
      const SweptValue* v = value_of(m, k);
      put(v ? csv_field(v->text) : std::string());
    }
    const DerivativeRow& d = r.row;
    put(csv_field(d.case_name));
    put(number_or_empty(d.mach));
    put(number_or_empty(d.alpha_deg));
    put(number_or_empty(d.cg_xD));
    put(to_string(d.quantity));
    put(to_string(d.method));
    put(number_or_empty(d.value));
    put(r.unit);
    put(d.mesh_level >= 0 ? std::to_string(d.mesh_level) : std::string());
    put(d.cells >= 0 ? std::to_string(d.cells) : std::string());
    put(number_or_empty(d.wall_s));
    put(number_or_empty(r.error_bar));
    put(csv_field(r.error_kind));
    put(number_or_empty(r.reference_value));
    put(csv_field(r.reference_source));
    put(number_or_empty(r.difference_pct));
    put(number_or_empty(r.direct_value));
    put(number_or_empty(r.transfer_difference_pct));
    put(std::isfinite(d.value) ? (d.converged ? "true" : "false") : "");
    put(csv_field(m.status));
    put(number_or_empty(m.wall_s));
    put(number_or_empty(m.core_s));
    put(csv_field(m.made_by));
    out += '\n';
  }
  return out;
}

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

std::string summary_json(const SweepSummary& s, const std::vector<SummaryRow>& rows) {
  nlohmann::ordered_json j;
  j["case"] = s.case_name;
  j["keys"] = s.keys;
  auto& members = j["members"] = nlohmann::ordered_json::array();
  for (const auto& m : s.members) {
    nlohmann::ordered_json e;
    e["name"] = m.name;
    for (const auto& v : m.values) e["values"][v.key] = std::isfinite(v.number) ? nlohmann::ordered_json(v.number) : nlohmann::ordered_json(v.text);
    e["status"] = m.status;
    e["wall_s"] = number_or_null(m.wall_s);
    e["core_s"] = number_or_null(m.core_s);
    e["made_by"] = m.made_by;
    members.push_back(std::move(e));
  }
  auto& out = j["rows"] = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    nlohmann::ordered_json e;
    e["member"] = s.members[r.member].name;
    e["quantity"] = std::string(to_string(r.row.quantity));
    e["method"] = std::string(to_string(r.row.method));
    e["value"] = number_or_null(r.row.value);
    e["unit"] = r.unit;
    e["mach"] = number_or_null(r.row.mach);
    e["alpha_deg"] = number_or_null(r.row.alpha_deg);
    e["cg_xD"] = number_or_null(r.row.cg_xD);
    e["mesh_level"] = r.row.mesh_level >= 0 ? nlohmann::ordered_json(r.row.mesh_level) : nullptr;
    e["cells"] = r.row.cells >= 0 ? nlohmann::ordered_json(r.row.cells) : nullptr;
    e["wall_s"] = number_or_null(r.row.wall_s);
    e["converged"] = std::isfinite(r.row.value) ? nlohmann::ordered_json(r.row.converged) : nullptr;
    e["error_bar"] = number_or_null(r.error_bar);
    e["error_kind"] = r.error_kind;
    e["reference_value"] = number_or_null(r.reference_value);
    e["reference_source"] = r.reference_source;
    e["difference_pct"] = number_or_null(r.difference_pct);
    e["direct_value"] = number_or_null(r.direct_value);
    e["transfer_difference_pct"] = number_or_null(r.transfer_difference_pct);
    out.push_back(std::move(e));
  }
  return j.dump(2) + "\n";
}

std::string summary_md(const SweepSummary& s, const std::vector<SummaryRow>& rows) {
  std::ostringstream md;
  md << "# Sweep summary: " << s.case_name << "\n\n";
  int unconverged = 0;
  for (const auto& r : rows) unconverged += std::isfinite(r.row.value) && !r.row.converged;
  md << "Written by dynstab from the members' `derivatives.csv`. Derivatives per radian (damping per radian of "
        "q* = qD/(2V) or p* = pD/(2V)), moments about the member's CG. The error bar is the mesh study's (GCI of "
        "Celik et al. 2008, or the change from the next coarser level); the reference is the nearest published value "
        "of `data/reference/` (free-flight Table IX preferred to single shots, Mach within 0.1).\n\n";
  if (unconverged > 0)
    md << "**" << unconverged << " value(s) marked \"not converged\"**: a solve behind them stopped at its iteration "
          "limit before its convergence criteria held.\n\n";
  std::set<Quantity> quantities;
  for (const auto& r : rows) quantities.insert(r.row.quantity);
  for (Quantity q : quantities) {
    md << "## " << quantity_label(q) << "\n\n| member |";
    for (const auto& k : s.keys) md << " " << k << " |";
    md << " method | value | error bar | reference | difference |\n|---|";
    for (std::size_t k = 0; k < s.keys.size(); ++k) md << "---|";
    md << "---|---|---|---|---|\n";
    for (const auto& r : rows) {
      if (r.row.quantity != q) continue;
      const SummaryMember& m = s.members[r.member];
      md << "| " << m.name << " |";
      for (const auto& k : s.keys) {
        const SweptValue* v = value_of(m, k);
        md << " " << (v ? v->text : "") << " |";
      }
      md << " " << to_string(r.row.method) << " | "
         << (std::isfinite(r.row.value) ? short_text(r.row.value, "%.6g") + (r.row.converged ? "" : " (not converged)")
                                        : "– (" + m.status + ")")
         << " | "
         << (std::isfinite(r.error_bar) ? "± " + short_text(r.error_bar, "%.3g") + " (" + r.error_kind + ")"
                                        : r.error_kind.empty() ? "–" : r.error_kind)
         << " | "
         << (r.reference_source.empty() ? "–" : short_text(r.reference_value, "%.4g") + " (" + r.reference_source + ")")
         << " | " << (std::isfinite(r.difference_pct) ? short_text(r.difference_pct, "%+.1f") + " %" : "–") << " |\n";
    }
    md << "\n";
  }
  bool checked = false;
  for (const auto& r : rows) checked = checked || std::isfinite(r.transfer_difference_pct);
  if (checked) {
    md << "## CG transfer against a direct run\n\nThe motions ran about one CG; the derivatives about the other CGs "
          "are moved there by the rigid transfer (`cg_transfer`). One member also ran about its own CG:\n\n"
          "| member | quantity | transferred | direct (harmonic LSQ) | difference |\n|---|---|---|---|---|\n";
    for (const auto& r : rows)
      if (std::isfinite(r.transfer_difference_pct))
        md << "| " << s.members[r.member].name << " | " << to_string(r.row.quantity) << " | "
           << short_text(r.row.value, "%.6g") << " | " << short_text(r.direct_value, "%.6g") << " | "
           << short_text(r.transfer_difference_pct, "%+.2f") << " % |\n";
    md << "\n";
  }
  md << "## Cost of each member\n\nWall time of every task the member used (tasks shared between members count "
        "for each), and core seconds (wall time × threads given).\n\n| member | status | wall s | core s | made by |\n"
        "|---|---|---|---|---|\n";
  for (const auto& m : s.members)
    md << "| " << m.name << " | " << m.status << " | " << short_text(m.wall_s, "%.0f") << " | "
       << short_text(m.core_s, "%.0f") << " | " << (m.made_by.empty() ? "–" : m.made_by) << " |\n";
  return md.str();
}

/// summary_<quantity>.csv/.gp/.png: the value against the first swept key (its number),
/// one series per method and value of the other keys, error bars where there are any,
/// the references against Mach when Mach is swept, else the nearest one as a line.
std::vector<fs::path> plot_quantity(const fs::path& folder, const SweepSummary& s, const std::vector<SummaryRow>& rows,
                                    Quantity q, std::span<const ReferencePoint> references, bool png) {
  // The x key: the first numeric swept key other than the mesh level (the level if alone).
  std::string x_key;
  for (const auto& k : s.keys)
    if (k != mesh_key && !s.members.empty() && value_of(s.members.front(), k) &&
        std::isfinite(value_of(s.members.front(), k)->number)) {
      x_key = k;
      break;
    }
  if (x_key.empty()) x_key = s.keys.empty() ? "" : s.keys.front();
  if (x_key.empty()) return {};

  // Keys that take one value per x (zipped with it, e.g. a CPRM's start angle with α)
  // name no series of their own.
  std::set<std::string> follows_x;
  for (const auto& k : s.keys) {
    if (k == x_key) continue;
    std::map<std::string, std::string> seen;
    bool one = true;
    for (const auto& m : s.members) {
      const SweptValue *xv = value_of(m, x_key), *kv = value_of(m, k);
      if (!xv || !kv) continue;
      auto [it, added] = seen.emplace(xv->text, kv->text);
      one = one && (added || it->second == kv->text);
    }
    if (one) follows_x.insert(k);
  }
  struct Point {
    double x, y, bar;
  };
  std::vector<Point> unconverged;  // marked on top of their series
  std::map<std::string, std::vector<Point>> ours;  // series label -> points (NaN y: a gap)
  std::vector<std::string> order;
  for (const auto& r : rows) {
    if (r.row.quantity != q) continue;
    const SummaryMember& m = s.members[r.member];
    const SweptValue* xv = value_of(m, x_key);
    if (!xv) continue;
    std::string label = "dynstab " + std::string(to_string(r.row.method));
    for (const auto& v : m.values)
      if (v.key != x_key && !follows_x.count(v.key)) label += ", " + v.key.substr(v.key.rfind('.') + 1) + " " + v.text;
    if (!ours.count(label)) order.push_back(label);
    ours[label].push_back({xv->number, r.row.value, r.error_bar});
    if (std::isfinite(r.row.value) && !r.row.converged) unconverged.push_back({xv->number, r.row.value, nan});
  }
  if (ours.empty()) return {};

  const std::string stem = "summary_" + std::string(to_string(q));
  std::string csv = "series,x,value,error_bar,label\n";
  int index = 0;
  std::ostringstream band_plot, ours_plot, refs_plot;  // drawn in this order: the band behind
  std::ostringstream* plot = &ours_plot;
  auto next = [](std::ostringstream& os) -> std::ostringstream& {
    if (os.tellp() > 0) os << ", \\\n";
    os << "  ";
    return os;
  };
  auto add = [&](const std::string& label, std::vector<Point> pts, const std::string& style, bool bars) {
    ++index;
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    for (const auto& p : pts)
      csv += std::to_string(index) + "," + format_number(p.x) + "," + (std::isfinite(p.y) ? format_number(p.y) : "NaN") +
             "," + (std::isfinite(p.bar) ? format_number(p.bar) : "0") + "," + csv_field(label) + "\n";
    next(*plot) << "data using 2:(column(1) == " << index << " ? column(3) : NaN) " << style << " title "
                << gp_string(label);
    if (bars)
      next(*plot) << "data using 2:(column(1) == " << index << " && column(4) > 0 ? column(3) : NaN):4 with yerrorbars lc "
           << index << " pt 7 ps 0.8 notitle";
  };
  for (const auto& label : order) {
    const bool bars = std::any_of(ours[label].begin(), ours[label].end(), [](const Point& p) { return std::isfinite(p.bar); });
    add(label, ours[label], "with linespoints lw 2 pt 7 ps 1.2 lc " + std::to_string(index + 1), bars);
  }

  if (!unconverged.empty())
    add("not converged (solve stopped at its iteration limit)", unconverged, "with points pt 6 ps 3 lw 2 lc rgb '#d00000'",
        false);

  // References: against Mach, every series of that quantity (and CG, for moments); else
  // the one nearest to the sweep's first row, as a horizontal line.
  double cg = nan;
  for (const auto& r : rows)
    if (r.row.quantity == q && std::isfinite(r.row.cg_xD)) {
      cg = r.row.cg_xD;
      break;
    }
  if (x_key == "flow.mach") {
    std::map<std::string, std::vector<Point>> refs;
    std::vector<Point> band;  // free-flight multi-fits, ± the single shots' rms scatter
    for (const auto& r : references) {
      if (r.quantity != q || r.quantity_label.find("linear theory") != std::string::npos) continue;
      if (depends_on_cg(q) && !(std::abs(leading_number(r.cg) - cg) <= 0.05)) continue;
      const double alpha = leading_number(r.alpha);
      if (std::isfinite(alpha) && std::abs(alpha) > 0.5) continue;
      refs[detail::reference_label(r)].push_back({r.mach, r.value, nan});
      if (r.kind == "experiment_free_flight" && r.table_fig.rfind("Table IX", 0) == 0) band.push_back({r.mach, r.value, nan});
    }
    // The scatter of single free-flight shots about the multi-fit curve (relative rms).
    std::sort(band.begin(), band.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    double sum = 0.0;
    int n = 0;
    for (const auto& r : references) {
      if (r.quantity != q || r.kind != "experiment_free_flight" || r.table_fig.rfind("Table VIII", 0) != 0) continue;
      if (band.size() < 2 || r.mach < band.front().x || r.mach > band.back().x) continue;
      std::vector<double> bx, by;
      for (const auto& p : band) bx.push_back(p.x), by.push_back(p.y);
      const double curve = detail::interpolate(bx, by, r.mach);
      if (curve != 0.0) sum += std::pow((r.value - curve) / curve, 2), ++n;
    }
    int ref_index = 0;
    plot = &refs_plot;
    for (auto& [label, pts] : refs) {
      ++ref_index;
      add(label, pts, "with points pt " + std::to_string(4 + 2 * (ref_index % 6)) + " ps 1.3 lc rgb '#" +
                          (ref_index % 3 == 0 ? std::string("808080") : ref_index % 3 == 1 ? "b05000" : "006080") + "'",
          false);
    }
    if (n >= 3 && band.size() >= 2) {
      const double rel = std::sqrt(sum / n);
      std::vector<Point> pts = band;
      for (auto& p : pts) p.bar = std::abs(p.y) * rel;
      ++index;
      for (const auto& p : pts)
        csv += std::to_string(index) + "," + format_number(p.x) + "," + format_number(p.y) + "," + format_number(p.bar) +
               ",free-flight scatter\n";
      next(band_plot) << "data using 2:(column(1) == " << index << " ? column(3) - column(4) : NaN):(column(1) == " << index
           << " ? column(3) + column(4) : NaN) with filledcurves fs transparent solid 0.15 noborder lc rgb '#b05000' "
              "title "
           << gp_string("free flight: single-shot scatter about Table IX (rms " + short_text(100 * rel, "%.0f") + " %, " +
                        std::to_string(n) + " shots)");
    }
  } else {
    for (const auto& r : rows)
      if (r.row.quantity == q && !r.reference_source.empty()) {
        next(refs_plot) << format_number(r.reference_value) << " with lines dt 2 lw 2 lc rgb '#b05000' title "
             << gp_string("reference " + short_text(r.reference_value, "%.4g") + ": " + r.reference_source);
        break;
      }
  }

  std::ostringstream gp;
  gp << "# " << quantity_label(q) << " against " << x_key << ": sweep " << s.case_name << "\n";
  gp << "# Written by dynstab; run `gnuplot " << stem << ".gp` in this folder.\n";
  gp << "if (!exists(\"outfile\")) outfile = " << gp_string(stem + ".png") << "\n";
  gp << "set terminal pngcairo size 1000,760 noenhanced font ',11'\nset output outfile\n";
  gp << "set datafile separator ','\nset grid\nset key below left Left reverse height 1.5\n";
  gp << "set title " << gp_string(quantity_label(q).substr(0, quantity_label(q).find(" [")) + ": " + s.case_name) << "\n";
  gp << "set xlabel " << gp_string(axis_label(x_key)) << "\nset ylabel " << gp_string(quantity_label(q)) << "\n";
  gp << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  gp << "data = " << gp_string(stem + ".csv") << "\n";
  std::string all = band_plot.str();
  for (const std::string& part : {ours_plot.str(), refs_plot.str()})
    if (!part.empty()) all += (all.empty() ? "" : ", \\\n") + part;
  gp << "plot \\\n" << all << "\n";

  return detail::emit_plot(folder / stem, csv, gp.str(), png);
}

}  // namespace

std::vector<fs::path> write_sweep_summary(const fs::path& folder, const SweepSummary& s,
                                          std::span<const ReferencePoint> references, bool png) {
  const std::vector<SummaryRow> rows = summary_rows(s, references);
  std::vector<fs::path> files = {folder / "summary.csv", folder / "summary.json", folder / "summary.md"};
  write_file_atomic(files[0], summary_csv(s, rows));
  write_file_atomic(files[1], summary_json(s, rows));
  write_file_atomic(files[2], summary_md(s, rows));
  std::set<Quantity> quantities;
  for (const auto& r : rows) quantities.insert(r.row.quantity);
  for (Quantity q : quantities) {
    auto f = plot_quantity(folder, s, rows, q, references, png);
    files.insert(files.end(), f.begin(), f.end());
  }
  return files;
}

}  // namespace dynstab::postproc
