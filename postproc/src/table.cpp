// The tidy derivative table (derivatives.csv / derivatives.json) and the reference data.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {
namespace {

constexpr std::array<std::pair<Quantity, std::string_view>, 8> quantity_names = {{
    {Quantity::CA, "CA"},
    {Quantity::CN, "CN"},
    {Quantity::Cm, "Cm"},
    {Quantity::Cm_alpha, "Cm_alpha"},
    {Quantity::CN_alpha, "CN_alpha"},
    {Quantity::Cmq_plus_Cmalphadot, "Cmq_plus_Cmalphadot"},
    {Quantity::Clp, "Clp"},
    {Quantity::CNq_plus_CNalphadot, "CNq_plus_CNalphadot"},
}};
// Missile DATCOM's output columns (Blake, Missile DATCOM User's Manual, AFRL-VA-WP-TR-1998-3009):
// body axes about XCG, derivatives per radian with DERIV RAD, rates q LREF/(2V) and
// p LATREF/(2V). DATCOM prints CMQ and CMAD (CNQ and CNAD) apart; a forced pitch measures
// their sum (Eq. 3.8).
constexpr std::array<std::pair<Quantity, std::string_view>, 8> datcom_names = {{
    {Quantity::CA, "CA"},
    {Quantity::CN, "CN"},
    {Quantity::Cm, "CM"},
    {Quantity::Cm_alpha, "CMA"},
    {Quantity::CN_alpha, "CNA"},
    {Quantity::Cmq_plus_Cmalphadot, "CMQ+CMAD"},
    {Quantity::Clp, "CLLP"},
    {Quantity::CNq_plus_CNalphadot, "CNQ+CNAD"},
}};
constexpr std::array<std::pair<Method, std::string_view>, 6> method_names = {{
    {Method::static_run, "static"},
    {Method::harmonic_lsq, "harmonic_lsq"},
    {Method::harmonic_fourier, "harmonic_fourier"},
    {Method::cprm, "cprm"},
    {Method::crrm, "crrm"},
    {Method::cg_transfer, "cg_transfer"},
}};

template <class Table>
std::string choices(const Table& table) {
  std::string out;
  for (const auto& [v, n] : table) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

// The columns tables have had since the converged mark, then the self-describing ones;
// a table with only the first (older dynstab, a result store) still reads.
constexpr std::size_t core_columns = 11;
constexpr std::array<std::string_view, 15> table_columns = {
    "case",   "mach",      "alpha_deg", "cg_xD", "quantity",        "method",           "value",      "mesh_level",
    "cells",  "wall_s",    "converged", "unit",  "reference_value", "reference_source", "datcom_name"};

std::string header_text(std::size_t n_columns) {
  std::string out;
  for (std::size_t i = 0; i < n_columns; ++i) {
    if (i) out += ',';
    out += table_columns[i];
  }
  return out;
}

bool parse_double(std::string_view s, double& v) {
  const char* e = s.data() + s.size();
  auto r = std::from_chars(s.data(), e, v);
  return !s.empty() && r.ec == std::errc() && r.ptr == e;
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    out.push_back(text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos));
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
  }
  return out;
}

}  // namespace

std::string_view to_string(Quantity quantity) {
  for (const auto& [q, n] : quantity_names) {
    if (q == quantity) return n;
  }
  return "?";
}

std::string_view to_string(Method method) {
  for (const auto& [m, n] : method_names) {
    if (m == method) return n;
  }
  return "?";
}

std::string_view unit_of(Quantity quantity) {
  switch (quantity) {
    case Quantity::CA:
    case Quantity::CN:
    case Quantity::Cm: return "1";
    default: return "1/rad";
  }
}

std::string_view datcom_name(Quantity quantity) {
  for (const auto& [q, n] : datcom_names) {
    if (q == quantity) return n;
  }
  return "?";
}

bool depends_on_cg(Quantity q) {
  return q == Quantity::Cm || q == Quantity::Cm_alpha || q == Quantity::Cmq_plus_Cmalphadot ||
         q == Quantity::CNq_plus_CNalphadot;
}

Quantity parse_quantity(std::string_view name) {
  for (const auto& [q, n] : quantity_names) {
    if (n == name) return q;
  }
  throw InputError("quantity '" + std::string(name) + "': expected one of " + choices(quantity_names));
}

Method parse_method(std::string_view name) {
  for (const auto& [m, n] : method_names) {
    if (n == name) return m;
  }
  throw InputError("method '" + std::string(name) + "': expected one of " + choices(method_names));
}

std::string format_derivatives_csv(std::span<const DerivativeRow> rows) {
  std::string out = header_text(table_columns.size()) + '\n';
  for (const auto& r : rows) {
    out += detail::csv_field(r.case_name) + ',' + detail::format_number(r.mach) + ',' +
           detail::format_number(r.alpha_deg) + ',' + detail::format_number(r.cg_xD) + ',' +
           std::string(to_string(r.quantity)) + ',' + std::string(to_string(r.method)) + ',' +
           detail::format_number(r.value) + ',' + (r.mesh_level >= 0 ? std::to_string(r.mesh_level) : "") + ',' +
           (r.cells >= 0 ? std::to_string(r.cells) : "") + ',' +
           (std::isfinite(r.wall_s) ? detail::format_number(r.wall_s) : "") + ',' + (r.converged ? "true" : "false") +
           ',' + std::string(unit_of(r.quantity)) + ',' +
           (std::isfinite(r.reference_value) ? detail::format_number(r.reference_value) : "") + ',' +
           detail::csv_field(r.reference_source) + ',' + std::string(datcom_name(r.quantity)) + '\n';
  }
  return out;
}

std::string format_derivatives_json(std::span<const DerivativeRow> rows) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    nlohmann::ordered_json j;
    j["case"] = r.case_name;
    j["mach"] = r.mach;
    j["alpha_deg"] = r.alpha_deg;
    j["cg_xD"] = r.cg_xD;
    j["quantity"] = std::string(to_string(r.quantity));
    j["method"] = std::string(to_string(r.method));
    j["value"] = r.value;
    j["mesh_level"] = r.mesh_level >= 0 ? nlohmann::ordered_json(r.mesh_level) : nlohmann::ordered_json();
    j["cells"] = r.cells >= 0 ? nlohmann::ordered_json(r.cells) : nlohmann::ordered_json();
    j["wall_s"] = std::isfinite(r.wall_s) ? nlohmann::ordered_json(r.wall_s) : nlohmann::ordered_json();
    j["converged"] = r.converged;
    j["unit"] = std::string(unit_of(r.quantity));
    j["reference_value"] =
        std::isfinite(r.reference_value) ? nlohmann::ordered_json(r.reference_value) : nlohmann::ordered_json();
    j["reference_source"] =
        r.reference_source.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.reference_source);
    j["datcom_name"] = std::string(datcom_name(r.quantity));
    arr.push_back(std::move(j));
  }
  return arr.dump(2) + "\n";
}

std::vector<DerivativeRow> parse_derivatives_csv(std::string_view text, const std::string& source) {
  const std::string src = source.empty() ? std::string("derivatives.csv") : source;
  auto fail = [&](std::size_t line, const std::string& what) {
    return InputError(src + ":" + std::to_string(line) + ": " + what);
  };
  const auto lines = lines_of(text);
  if (lines.empty()) throw fail(1, "empty file, expected the header line");
  std::vector<std::string> header;
  try {
    header = detail::split_csv(lines[0]);
  } catch (const std::invalid_argument&) {
    throw fail(1, "unclosed quote");
  }
  const std::size_t n_columns = header.size();
  if ((n_columns != core_columns && n_columns != table_columns.size()) ||
      !std::equal(header.begin(), header.end(), table_columns.begin())) {
    throw fail(1, "header must be " + header_text(table_columns.size()) + " (or its first " +
                      std::to_string(core_columns) + " columns)");
  }
  std::vector<DerivativeRow> rows;
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::size_t line_no = l + 1;
    if (lines[l].find_first_not_of(" \t\r") == std::string_view::npos) continue;
    std::vector<std::string> f;
    try {
      f = detail::split_csv(lines[l]);
    } catch (const std::invalid_argument&) {
      throw fail(line_no, "unclosed quote");
    }
    if (f.size() != n_columns) {
      throw fail(line_no, "has " + std::to_string(f.size()) + " fields, expected " + std::to_string(n_columns));
    }
    DerivativeRow r;
    r.case_name = f[0];
    auto number = [&](std::size_t c, double& v) {
      if (!parse_double(f[c], v) || !std::isfinite(v)) {
        throw fail(line_no, "column " + std::to_string(c + 1) + " (" + std::string(table_columns[c]) + "): '" + f[c] +
                                "' is not a finite number");
      }
    };
    number(1, r.mach);
    number(2, r.alpha_deg);
    number(3, r.cg_xD);
    try {
      r.quantity = parse_quantity(f[4]);
      r.method = parse_method(f[5]);
    } catch (const InputError& e) {
      throw fail(line_no, e.what());
    }
    number(6, r.value);
    double v = 0.0;
    if (!f[7].empty()) {
      number(7, v);
      r.mesh_level = static_cast<int>(v);
    }
    if (!f[8].empty()) {
      number(8, v);
      r.cells = static_cast<std::int64_t>(v);
    }
    if (!f[9].empty()) number(9, r.wall_s);
    if (f[10] != "true" && f[10] != "false") throw fail(line_no, "column 11 (converged): '" + f[10] + "' is not true or false");
    r.converged = f[10] == "true";
    // unit and datcom_name follow from the quantity; the reference is what the table says.
    if (n_columns > core_columns) {
      if (!f[12].empty()) number(12, r.reference_value);
      r.reference_source = f[13];
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

void write_derivatives(const std::filesystem::path& folder, std::span<const DerivativeRow> rows) {
  write_file_atomic(folder / "derivatives.csv", format_derivatives_csv(rows));
  write_file_atomic(folder / "derivatives.json", format_derivatives_json(rows));
}

// ---- Reference data ---------------------------------------------------------------------

namespace {

/// Our quantity for a refdata label; false for labels we do not compare (Cmq alone, ...).
bool reference_quantity(std::string_view label, Quantity& q) {
  auto starts = [&](std::string_view p) { return label.substr(0, p.size()) == p; };
  if (starts("Cmq+Cmalphadot")) q = Quantity::Cmq_plus_Cmalphadot;
  else if (starts("Clp")) q = Quantity::Clp;
  else if (starts("CN_alpha")) q = Quantity::CN_alpha;
  else if (starts("Cm_alpha")) q = Quantity::Cm_alpha;
  else if (starts("CX0") || starts("CX (") || starts("CD0")) q = Quantity::CA;  // zero-yaw axial force
  else if (label == "CN") q = Quantity::CN;
  else return false;
  return true;
}

}  // namespace

std::vector<ReferencePoint> parse_reference_csv(std::string_view text, const std::string& src) {
  auto fail = [&](std::size_t line, const std::string& what) {
    return InputError(src + ":" + std::to_string(line) + ": " + what);
  };
  const auto lines = lines_of(text);
  if (lines.empty()) throw fail(1, "empty file");
  const auto header = detail::split_csv(lines[0]);
  const std::vector<std::string> want = {"mach", "alpha_deg", "cg_xD", "quantity", "value",
                                         "source", "table_fig", "kind", "precision", "notes"};
  if (header != want) throw fail(1, "header must be " + std::string("mach,alpha_deg,cg_xD,quantity,value,source,table_fig,kind,precision,notes"));
  std::vector<ReferencePoint> out;
  for (std::size_t l = 1; l < lines.size(); ++l) {
    if (lines[l].find_first_not_of(" \t\r") == std::string_view::npos) continue;
    std::vector<std::string> f;
    try {
      f = detail::split_csv(lines[l]);
    } catch (const std::invalid_argument&) {
      throw fail(l + 1, "unclosed quote");
    }
    if (f.size() != want.size()) {
      throw fail(l + 1, "has " + std::to_string(f.size()) + " fields, expected " + std::to_string(want.size()));
    }
    ReferencePoint r;
    if (!reference_quantity(f[3], r.quantity)) continue;
    if (!parse_double(f[0], r.mach)) throw fail(l + 1, "column 1 (mach): '" + f[0] + "' is not a number");
    if (!parse_double(f[4], r.value)) throw fail(l + 1, "column 5 (value): '" + f[4] + "' is not a number");
    r.alpha = f[1];
    r.cg = f[2];
    r.quantity_label = f[3];
    r.source = f[5];
    r.table_fig = f[6];
    r.kind = f[7];
    r.precision = f[8];
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<ReferencePoint> read_reference_csv(const std::filesystem::path& path) {
  return parse_reference_csv(read_file(path), path.string());
}

std::vector<ReferencePoint> builtin_references() {
  std::vector<ReferencePoint> out;
  for (const auto& [name, text] : detail::reference_tables()) {
    auto part = parse_reference_csv(text, "data/reference/" + std::string(name));
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

const ReferencePoint* nearest_reference(const DerivativeRow& row, std::span<const ReferencePoint> references) {
  const ReferencePoint* best = nullptr;
  auto rank = [&](const ReferencePoint& r) {
    // Table IX (one multi-fit per Mach group) before single shots, then the nearest Mach.
    const bool group = r.table_fig.rfind("Table IX", 0) == 0;
    return std::make_pair(group ? 0 : 1, std::abs(r.mach - row.mach));
  };
  for (const auto& r : references) {
    if (r.quantity != row.quantity || std::abs(r.mach - row.mach) > 0.1) continue;
    if (r.quantity_label.find("linear theory") != std::string::npos) continue;
    const double alpha = detail::leading_number(r.alpha);
    if (std::isfinite(alpha) && std::abs(alpha - row.alpha_deg) > 0.5) continue;
    if (!std::isfinite(alpha) && std::abs(row.alpha_deg) > 0.5) continue;
    if (depends_on_cg(r.quantity)) {
      const double cg = detail::leading_number(r.cg);
      if (!std::isfinite(cg) || std::abs(cg - row.cg_xD) > 0.05) continue;
    }
    if (!best || rank(r) < rank(*best)) best = &r;
  }
  return best;
}

std::string reference_citation(const ReferencePoint& reference) {
  return detail::reference_label(reference) + ", M " + detail::format_number(reference.mach);
}

void add_references(std::span<DerivativeRow> rows, std::span<const ReferencePoint> references) {
  for (auto& row : rows) {
    const ReferencePoint* ref = nearest_reference(row, references);
    row.reference_value = ref ? ref->value : std::numeric_limits<double>::quiet_NaN();
    row.reference_source = ref ? reference_citation(*ref) : std::string();
  }
}

std::vector<ReferencePoint> read_references(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    if (e.path().extension() == ".csv" && e.path().filename() != "geometry.csv") files.push_back(e.path());
  }
  if (ec) throw IoError(folder.string() + ": cannot list the reference folder: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<ReferencePoint> out;
  for (const auto& f : files) {
    auto part = read_reference_csv(f);
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

}  // namespace dynstab::postproc
