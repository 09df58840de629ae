// Reading, hash text and documentation of declared case keys (dynstab/case_schema.hpp).
#include "dynstab/case_schema.hpp"

#include <cstdio>

namespace dynstab {

namespace {

constexpr double unbounded = 1e308;

std::string type_text(const KeyDoc& d) {
  std::string t;
  switch (d.type) {
    case KeyType::number: t = "number"; break;
    case KeyType::integer: t = "integer"; break;
    case KeyType::boolean: t = "boolean"; break;
    case KeyType::text: t = "string"; break;
    case KeyType::choice: t = "string"; break;
    case KeyType::numbers: t = "number or list"; break;
  }
  return d.unit.empty() ? t : t + ", " + d.unit;
}

std::string escape_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string choice_list(const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  return list;
}

}  // namespace

std::vector<RenamedKey> moved_into(const std::string& sub, const std::vector<std::pair<std::string, std::string>>& keys) {
  std::vector<RenamedKey> out;
  for (const auto& [old_name, new_name] : keys) out.push_back({old_name, "[{table}." + sub + "] " + new_name});
  return out;
}

std::vector<RenamedKey> moved_into(const std::string& sub, std::initializer_list<const char*> keys) {
  std::vector<std::pair<std::string, std::string>> same;
  for (const char* k : keys) same.emplace_back(k, k);
  return moved_into(sub, same);
}

std::string hash_number(double value) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", value);
  return b;
}

std::string range_text(const Bounds& b, KeyType type) {
  if (type != KeyType::number && type != KeyType::integer && type != KeyType::numbers) return "";
  const bool has_lo = b.lo > -unbounded, has_hi = b.hi < unbounded;
  const std::string v = b.magnitude ? "|v| " : "";
  if (has_lo && has_hi)
    return (b.magnitude ? v + "in " : std::string()) + (b.lo_open ? "(" : "[") + format_number(b.lo) + ", " +
           format_number(b.hi) + (b.hi_open ? ")" : "]");
  if (has_lo) return v + (b.lo_open ? "> " : "≥ ") + format_number(b.lo);
  if (has_hi) return v + (b.hi_open ? "< " : "≤ ") + format_number(b.hi);
  return "";
}

std::string recommended_text(const Recommended& r) {
  const Bounds& b = r.range;
  const bool has_lo = b.lo > -unbounded && !(b.magnitude && b.lo == 0.0), has_hi = b.hi < unbounded;
  const std::string v = b.magnitude ? "|v| " : "";
  if (has_lo && has_hi)
    return "rec. " + v + "[" + format_number(b.lo) + ", " + format_number(b.hi) + "] (below: " + r.why_below +
           "; above: " + r.why_above + ")";
  if (has_lo) return "rec. " + v + "≥ " + format_number(b.lo) + " (" + r.why_below + ")";
  if (has_hi) return "rec. " + v + "≤ " + format_number(b.hi) + " (" + r.why_above + ")";
  return "";
}

std::string default_value_text(const KeyValue& value) {
  if (const double* d = std::get_if<double>(&value)) return format_number(*d);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&value)) return "\"" + *s + "\"";
  const auto& list = std::get<std::vector<double>>(value);
  std::string out = "[";
  for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : "") + format_number(list[i]);
  return out + "]";
}

namespace detail {

std::pair<std::string, std::string> split_name(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos) return {"", name};
  return {name.substr(0, dot), name.substr(dot + 1)};
}

std::optional<KeyValue> read_value(Section& s, std::string_view leaf, const KeyDoc& d) {
  if (!s.has(leaf) && !d.required) return std::nullopt;
  switch (d.type) {
    case KeyType::number: {
      // 0 turns the feature off; any other value must lie in the valid range.
      const double v = s.number(leaf, d.zero_is_off ? Bounds{} : d.valid);
      if (d.zero_is_off && v == 0.0) return KeyValue(v);
      if (!d.valid.contains(v)) s.fail(leaf, "0 (off) or " + d.valid.describe());
      if (d.recommended) s.warn_outside(leaf, v, *d.recommended);
      return KeyValue(v);
    }
    case KeyType::integer: {
      const std::int64_t v = s.integer(leaf, d.zero_is_off ? Bounds{} : d.valid);
      if (d.zero_is_off && v == 0) return KeyValue(v);
      if (!d.valid.contains(static_cast<double>(v))) s.fail(leaf, "0 (off) or " + d.valid.describe("an integer"));
      if (d.recommended) s.warn_outside(leaf, static_cast<double>(v), *d.recommended);
      return KeyValue(v);
    }
    case KeyType::boolean: return KeyValue(s.boolean(leaf, false));
    case KeyType::text: return KeyValue(s.string(leaf));
    case KeyType::choice: {
      if (!s.has(leaf)) s.fail(leaf, "one of " + choice_list(d.choices) + " (this key is required)");
      const std::string v = s.string(leaf);
      for (const std::string& c : d.choices)
        if (c == v) return KeyValue(v);
      s.fail(leaf, "one of " + choice_list(d.choices) + ", got \"" + v + "\"");
    }
    case KeyType::numbers: {
      std::vector<double> v = s.numbers(leaf, {}, d.valid);
      if (d.recommended)
        for (double x : v) s.warn_outside(leaf, x, *d.recommended);
      return KeyValue(std::move(v));
    }
  }
  return std::nullopt;
}

void fail_not_applying(Section& s, std::string_view leaf, const KeyDoc& d) {
  s.fail(leaf, d.applies + " for this key (it applies only then)");
}

void refuse_renamed(const Section& s, const std::vector<RenamedKey>& renamed) {
  for (const RenamedKey& r : renamed)
    if (s.has(r.old_name)) {
      std::string where = r.new_name;
      for (std::size_t at; (at = where.find("{table}")) != std::string::npos;) where.replace(at, 7, s.path());
      s.fail(r.old_name, "this key under its new name, " + where);
    }
}

std::string value_text(const KeyValue& value, const HashForm& form) {
  if (const double* d = std::get_if<double>(&value)) return hash_number(*d);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? form.true_text : form.false_text;
  if (const std::string* s = std::get_if<std::string>(&value)) return *s;
  std::string out;
  for (double x : std::get<std::vector<double>>(value)) out += hash_number(x) + ",";
  return out;
}

}  // namespace detail

std::string key_table_markdown(const std::vector<KeyDoc>& docs) {
  std::string out = "| key | type | default | applies | range / meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const KeyDoc& d : docs) {
    std::string range = d.type == KeyType::choice ? choice_list(d.choices) : range_text(d.valid, d.type);
    if (!d.range_note.empty()) range += (range.empty() ? "" : " ") + d.range_note;
    if (d.zero_is_off) range = "0 (off) or " + range;
    if (d.recommended) range += (range.empty() ? "" : ", ") + recommended_text(*d.recommended);
    const std::string meaning = range.empty() ? d.doc : d.doc.empty() ? range : range + "; " + d.doc;
    out += "| `" + d.name + "` | " + type_text(d) + " | " + escape_cell(d.default_text) + " | " +
           escape_cell(d.applies) + " | " + escape_cell(meaning) + " |\n";
  }
  return out;
}

}  // namespace dynstab
