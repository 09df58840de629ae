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

namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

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
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

}  // namespace

// ---- Bounds ----------------------------------------------------------------------

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Bounds::describe(std::string_view what) const {
  const bool has_lo = lo > -1e307, has_hi = hi < 1e307;
  std::string s(what);
  if (has_lo && has_hi)
    return s + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return s + (lo_open ? " > " : " >= ") + format_number(lo);
  if (has_hi) return s + (hi_open ? " < " : " <= ") + format_number(hi);
  return std::string("a finite ") + std::string(what.substr(what.find(' ') + 1));
}

// ---- Section ---------------------------------------------------------------------

Section::Section(std::shared_ptr<const SectionData> data, std::string file, std::string path)
    : data_(std::move(data)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::vector<std::string>>()) {}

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

std::vector<std::int64_t> Section::integers(std::string_view key, std::vector<std::int64_t> fallback,
                                            Bounds bounds) {
  const toml::node* n = lookup(data_.get(), key);
  if (!n) return fallback;
  used_->emplace_back(key);
  std::vector<std::int64_t> out;
  auto take = [&](const toml::node& e, std::size_t index, bool in_list) {
    auto i = e.value_exact<std::int64_t>();
    if (!i)
      fail(key, bounds.describe("an integer") + " or a list of them, got " + type_name(e) +
                    (in_list ? " at position " + std::to_string(index) : ""));
    if (!bounds.contains(static_cast<double>(*i))) fail(key, bounds.describe("an integer"));
    out.push_back(*i);
  };
  if (const toml::array* a = n->as_array()) {
    if (a->empty()) fail(key, "a non-empty list");
    for (std::size_t i = 0; i < a->size(); ++i) take(*a->get(i), i, true);
  } else {
    take(*n, 0, false);
  }
  return out;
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
  return Section(d, file_, dotted(key));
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
  Section root(root_, file_, "");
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

}  // namespace dynstab
