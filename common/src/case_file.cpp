// Checked TOML reading (see case_file.hpp). toml++ is included here only.
#include "dynstab/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "dynstab/atomic_file.hpp"

namespace dynstab {

struct SectionData {
  std::shared_ptr<const toml::table> root;  // keeps the parsed file alive
  const toml::table* table = nullptr;       // this section (nullptr: absent)
};

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

void fail_value(const std::string& where, std::string_view section, std::string_view key, double value,
                std::string_view expected) {
  throw InputError(where + ": " + std::string(section) + "." + std::string(key) + " = " + format_number(value) +
                   ": expected " + std::string(expected));
}

namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "a list";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::string value_text(const toml::node& n) {
  if (auto d = n.value_exact<double>()) return format_number(*d);  // -0.1, not -0.10000000000000001
  // A 5 000-character string would bury the message: its start and its length suffice.
  constexpr std::size_t shown = 60;
  if (auto str = n.value_exact<std::string>(); str && str->size() > shown + 20) {
    std::size_t cut = shown;
    while (cut > 0 && (static_cast<unsigned char>((*str)[cut]) & 0xC0) == 0x80) --cut;  // whole UTF-8 characters
    return "'" + str->substr(0, cut) + "...' (" + std::to_string(str->size()) + " bytes)";
  }
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

}  // namespace

// ---- Bounds ----------------------------------------------------------------------

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (magnitude) v = std::abs(v);
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Bounds::describe(std::string_view what) const {
  const bool has_lo = lo > -1e307, has_hi = hi < 1e307;
  std::string s(what);
  if (magnitude) s += " of magnitude";
  if (has_lo && has_hi)
    return s + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return s + (lo_open ? " > " : " >= ") + format_number(lo);
  if (has_hi) return s + (hi_open ? " < " : " <= ") + format_number(hi);
  return std::string("a finite ") + std::string(what.substr(what.find(' ') + 1));
}

std::string Recommended::judge(double v) const {
  if (range.contains(v)) return "";
  const double x = range.magnitude ? std::abs(v) : v;
  const std::string of = range.magnitude && v < 0 ? "magnitude " : "";
  const bool low = range.lo_open ? !(x > range.lo) : !(x >= range.lo);
  const std::string& why = low ? why_below : why_above;
  return of + (low ? "below " : "above ") + format_number(low ? range.lo : range.hi) +
         (why.empty() ? std::string() : ", " + why);
}

std::string CaseWarning::message() const {
  return file + ": " + key + " = " + format_number(value) + ": " + reason;
}

// ---- Section ---------------------------------------------------------------------

Section::Section(std::shared_ptr<const SectionData> data, std::string file, std::string path,
                 std::shared_ptr<WarningList> warnings)
    : data_(std::move(data)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::vector<std::string>>()), warnings_(std::move(warnings)) {}

bool Section::present() const { return data_ && data_->table; }

bool Section::has(std::string_view key) const {
  return present() && data_->table->contains(key);
}

std::string Section::dotted(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Section::fail(std::string_view key, std::string_view expected) const {
  std::string msg = file_ + ": " + dotted(key);
  if (has(key)) {
    const toml::node& n = *data_->table->get(key);
    if (!n.is_table() && !n.is_array()) msg += " = " + value_text(n);
  }
  throw InputError(msg + ": expected " + std::string(expected));
}

namespace {
const toml::node* lookup(const SectionData* d, std::string_view key) {
  if (!d || !d->table) return nullptr;
  return d->table->get(key);
}
}  // namespace

double Section::number(std::string_view key, Bounds bounds) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) fail(key, bounds.describe() + " (this key is required)");
  used_->emplace_back(key);
  double v = 0.0;
  if (auto f = n->value_exact<double>()) v = *f;
  else if (auto i = n->value_exact<std::int64_t>()) v = static_cast<double>(*i);
  else fail(key, bounds.describe() + ", got " + type_name(*n));
  if (!bounds.contains(v)) fail(key, bounds.describe());
  return v;
}

double Section::number(std::string_view key, double fallback, Bounds bounds) {
  if (!has(key)) return fallback;
  return number(key, bounds);
}

std::int64_t Section::integer(std::string_view key, Bounds bounds) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) fail(key, bounds.describe("an integer") + " (this key is required)");
  used_->emplace_back(key);
  auto i = n->value_exact<std::int64_t>();
  if (!i) fail(key, bounds.describe("an integer") + ", got " + type_name(*n));
  if (!bounds.contains(static_cast<double>(*i))) fail(key, bounds.describe("an integer"));
  return *i;
}

std::int64_t Section::integer(std::string_view key, std::int64_t fallback, Bounds bounds) {
  if (!has(key)) return fallback;
  return integer(key, bounds);
}

bool Section::boolean(std::string_view key, bool fallback) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) return fallback;
  used_->emplace_back(key);
  auto b = n->value_exact<bool>();
  if (!b) fail(key, "true or false, got " + type_name(*n));
  return *b;
}

std::string Section::string(std::string_view key) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) fail(key, "a string (this key is required)");
  used_->emplace_back(key);
  auto s = n->value_exact<std::string>();
  if (!s) fail(key, "a string, got " + type_name(*n));
  return *s;
}

std::string Section::string(std::string_view key, std::string fallback) {
  if (!has(key)) return fallback;
  return string(key);
}

std::vector<double> Section::numbers(std::string_view key, std::vector<double> fallback,
                                     Bounds bounds) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) return fallback;
  used_->emplace_back(key);
  std::vector<double> out;
  auto take = [&](const toml::node& e, std::size_t index, bool in_list) {
    double v = 0.0;
    if (auto f = e.value_exact<double>()) v = *f;
    else if (auto i = e.value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else
      fail(key, bounds.describe() + " or a list of them, got " + type_name(e) +
                    (in_list ? " at position " + std::to_string(index) : ""));
    if (!bounds.contains(v))
      fail(key, (in_list ? "every entry " : std::string()) + bounds.describe() +
                    (in_list ? "; entry " + std::to_string(index) + " is " + format_number(v) : ""));
    out.push_back(v);
  };
  if (const toml::array* a = n->as_array()) {
    if (a->empty()) fail(key, "a non-empty list");
    for (std::size_t i = 0; i < a->size(); ++i) take(*a->get(i), i, true);
  } else {
    take(*n, 0, false);
  }
  return out;
}

double Section::number(std::string_view key, double fallback, Bounds valid, const Recommended& recommended) {
  if (!has(key)) return fallback;
  const double v = number(key, valid);
  warn_outside(key, v, recommended);
  return v;
}

std::int64_t Section::integer(std::string_view key, std::int64_t fallback, Bounds valid,
                              const Recommended& recommended) {
  if (!has(key)) return fallback;
  const std::int64_t v = integer(key, valid);
  warn_outside(key, static_cast<double>(v), recommended);
  return v;
}

std::vector<double> Section::numbers(std::string_view key, std::vector<double> fallback, Bounds valid,
                                     const Recommended& recommended) {
  if (!has(key)) return fallback;
  std::vector<double> v = numbers(key, std::move(fallback), valid);
  for (double x : v) warn_outside(key, x, recommended);
  return v;
}

bool Section::warn_outside(std::string_view key, double value, const Recommended& recommended) const {
  const std::string reason = recommended.judge(value);
  if (reason.empty()) return false;
  warn(key, value, reason);
  return true;
}

void Section::warn(std::string_view key, double value, std::string_view reason) const {
  if (!warnings_) return;
  CaseWarning w{file_, dotted(key), value, std::string(reason)};
  for (const CaseWarning& old : *warnings_)
    if (old.key == w.key && old.reason == w.reason && (old.value == w.value || (std::isnan(old.value) && std::isnan(w.value))))
      return;
  warnings_->push_back(std::move(w));
}

Section Section::sub(std::string_view key) {
  const toml::node* n = lookup(data_.get(), key);
  auto d = std::make_shared<SectionData>();
  if (data_) d->root = data_->root;
  if (n) {
    used_->emplace_back(key);
    d->table = n->as_table();
    if (!d->table) fail(key, "a table, got " + type_name(*n));
  }
  return Section(d, file_, dotted(key), warnings_);
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!present()) return out;
  for (const auto& [k, v] : *data_->table) out.emplace_back(k.str());
  return out;
}

void Section::finish() const {
  if (!present()) return;
  for (const auto& [k, v] : *data_->table) {
    const std::string key(k.str());
    if (std::find(used_->begin(), used_->end(), key) == used_->end())
      throw InputError(file_ + ": unknown key " + dotted(key) + " (line " +
                       std::to_string(v.source().begin.line) + ")");
  }
}

std::string Section::canonical() const {
  if (!present()) return "{}";
  std::ostringstream os;
  os << toml::json_formatter{*data_->table};
  return os.str();
}

// ---- CaseFile --------------------------------------------------------------------

CaseFile CaseFile::parse(std::string_view text, std::string name) {
  CaseFile c;
  c.file_ = std::move(name);
  c.text_ = std::string(text);
  try {
    auto table = std::make_shared<toml::table>(toml::parse(c.text_, c.file_));
    auto d = std::make_shared<SectionData>();
    d->table = table.get();
    d->root = std::move(table);
    c.root_ = std::move(d);
  } catch (const toml::parse_error& e) {
    throw InputError(c.file_ + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  return c;
}

CaseFile CaseFile::load(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path.string() + ": case file not found");
  return parse(read_file(path), path.string());
}

Section CaseFile::section(std::string_view name) const {
  Section root(root_, file_, "", warnings_);
  return root.sub(name);
}

void CaseFile::check_sections(std::initializer_list<std::string_view> known) const {
  for (const auto& [k, v] : *root_->table) {
    if (std::find(known.begin(), known.end(), k.str()) != known.end()) {
      if (!v.is_table())
        throw InputError(file_ + ": " + std::string(k.str()) + ": expected a table [" +
                         std::string(k.str()) + "]");
      continue;
    }
    std::string list;
    for (auto s : known) list += (list.empty() ? "" : ", ") + std::string(s);
    throw InputError(file_ + ": unknown section " + std::string(k.str()) + " (line " +
                     std::to_string(v.source().begin.line) + "); expected one of: " + list);
  }
}

// ---- Sweeps ----------------------------------------------------------------------

std::string to_string(const SweepValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) return format_number(v);
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return v;
        else return std::to_string(v);
      },
      value);
}

std::string SweepAxis::dotted() const {
  std::string s;
  for (const auto& p : path) s += (s.empty() ? "" : ".") + p;
  return s;
}

namespace {
void collect_axes(const toml::table& t, std::vector<std::string>& path, const std::string& file,
                  std::vector<SweepAxis>& out) {
  for (const auto& [k, v] : t) {
    path.emplace_back(k.str());
    std::string dotted = "sweep";
    for (const auto& p : path) dotted += "." + p;
    if (path.size() == 1 && (path[0] == "mode" || path[0] == "max_members")) {
      path.pop_back();
      continue;
    }
    if (const toml::table* sub = v.as_table()) {
      collect_axes(*sub, path, file, out);
    } else if (const toml::array* a = v.as_array()) {
      if (a->empty()) throw InputError(file + ": " + dotted + ": expected a non-empty list of values");
      SweepAxis axis;
      axis.path = path;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        if (auto d = e.value_exact<double>()) axis.values.emplace_back(*d);
        else if (auto n = e.value_exact<std::int64_t>()) axis.values.emplace_back(*n);
        else if (auto b = e.value_exact<bool>()) axis.values.emplace_back(*b);
        else if (auto s = e.value_exact<std::string>()) axis.values.emplace_back(*s);
        else
          throw InputError(file + ": " + dotted + ": entry " + std::to_string(i) +
                           " is " + type_name(e) + "; expected a number, string or boolean");
      }
      out.push_back(std::move(axis));
    } else {
      throw InputError(file + ": " + dotted + " = " + value_text(v) +
                       ": expected a list of the values to sweep (e.g. [1.5, 2.0])");
    }
    path.pop_back();
  }
}
}  // namespace

std::vector<SweepAxis> CaseFile::sweep_axes(bool& zip) const {
  std::vector<SweepAxis> axes;
  zip = false;
  const toml::node* sweep = root_->table->get("sweep");
  if (!sweep) return axes;
  const toml::table* t = sweep->as_table();
  if (!t) throw InputError(file_ + ": sweep: expected a table [sweep]");
  if (const toml::node* mode = t->get("mode")) {
    auto m = mode->value_exact<std::string>();
    if (!m || (*m != "product" && *m != "zip"))
      throw InputError(file_ + ": sweep.mode: expected one of \"product\", \"zip\"");
    zip = *m == "zip";
  }
  std::int64_t max_members = default_max_sweep_members;
  if (const toml::node* cap = t->get("max_members")) {
    auto n = cap->value_exact<std::int64_t>();
    if (!n || *n < 1 || *n > 1000000)
      throw InputError(file_ + ": sweep.max_members = " + value_text(*cap) +
                       ": expected an integer in [1, 1000000] (the most members the sweep may have)");
    max_members = *n;
  }
  std::vector<std::string> path;
  collect_axes(*t, path, file_, axes);
  if (axes.empty()) throw InputError(file_ + ": [sweep] lists no key to sweep");
  // The member count from the list lengths alone, before any member is built: a product
  // is counted in floating point so that no number of axes can overflow it.
  double members = zip ? static_cast<double>(axes.front().values.size()) : 1.0;
  std::string counted;
  for (const auto& a : axes) {
    if (!zip) members *= static_cast<double>(a.values.size());
    counted += (counted.empty() ? "" : zip ? ", " : " x ") + std::to_string(a.values.size()) + " (sweep." +
               a.dotted() + ")";
  }
  if (members > static_cast<double>(max_members))
    throw InputError(file_ + ": the sweep has " + format_number(members) + " members (" + counted +
                     (zip ? " zipped" : "") + "), more than sweep.max_members = " + std::to_string(max_members) +
                     "; split it into several cases, or raise [sweep] max_members if you mean it");
  for (const auto& a : axes) {
    if (a.path.size() < 2)
      throw InputError(file_ + ": sweep." + a.dotted() +
                       ": expected a key inside a section, e.g. [sweep.flow] mach = [...]");
    if (a.path[0] == "case" || a.path[0] == "sweep")
      throw InputError(file_ + ": sweep." + a.dotted() + ": the [" + a.path[0] + "] section cannot be swept");
    // Every parent on the path must be a table (or absent) in the case itself.
    const toml::table* cur = root_->table;
    for (std::size_t i = 0; i + 1 < a.path.size() && cur; ++i) {
      const toml::node* n = cur->get(a.path[i]);
      if (!n) break;
      cur = n->as_table();
      if (!cur)
        throw InputError(file_ + ": sweep." + a.dotted() + ": " + a.path[i] + " is not a table in the case");
    }
    if (zip && a.values.size() != axes.front().values.size())
      throw InputError(file_ + ": sweep." + a.dotted() + " has " + std::to_string(a.values.size()) +
                       " values but sweep." + axes.front().dotted() + " has " +
                       std::to_string(axes.front().values.size()) + "; zip mode needs equal lengths");
  }
  return axes;
}

CaseFile CaseFile::with_values(const std::vector<std::pair<std::vector<std::string>, SweepValue>>& values,
                               const std::string& member_name) const {
  toml::table copy = *root_->table;
  copy.erase("sweep");
  for (const auto& [path, value] : values) {
    toml::table* cur = &copy;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      toml::node* n = cur->get(path[i]);
      if (!n) n = &cur->insert_or_assign(path[i], toml::table{}).first->second;
      cur = n->as_table();
    }
    std::visit([&](const auto& v) { cur->insert_or_assign(path.back(), v); }, value);
  }
  toml::node* meta = copy.get("case");
  if (!meta) meta = &copy.insert_or_assign("case", toml::table{}).first->second;
  meta->as_table()->insert_or_assign("name", member_name);
  std::ostringstream os;
  os << copy;
  CaseFile c = parse(os.str(), file_ + " [member " + member_name + "]");
  return c;
}

}  // namespace dynstab
