// One declaration per case-file key (docs/design.md, "Typed configuration per component, each
// key declared once").
//
// A stage lists the keys of its table once, as a KeyTable<Config>: each Key holds the
// key's name, type, default (the Config's own), valid and recommended ranges, unit, doc
// line, whether and how it enters the task hash and when it applies (a method, a motion
// type). That one list
//   * reads the table into a Config (read_keys: types, ranges, warnings, unknown keys,
//     keys that do not apply, renamed keys refused with their new name),
//   * writes the Config's hash text (canonical_text), and
//   * documents the table (key_docs → the README's key tables, `dynstab keys`; a test
//     fails when the README and the declarations differ).
// Checks between keys (a chord shorter than the body, ...) stay with the stage, after
// read_keys.
//
//   const KeyTable<SolverConfig>& solver_keys() {
//     static const KeyTable<SolverConfig> t{"solver", {
//         Key<SolverConfig>::number("cfl", &SolverConfig::cfl)
//             .range(Bounds::closed(0.01, 2.0))
//             .describe("Courant number"),
//         ...}};
//     return t;
//   }
//
// A key in a sub-table has a dotted name ("implicit.newton_krylov": newton_krylov in
// [solver.implicit]); a method's knobs sit in the method's sub-table.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "dynstab/case_file.hpp"

namespace dynstab {

enum class KeyType { number, integer, boolean, text, choice, numbers };

/// A key's value, whatever its type.
using KeyValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

/// How a key's value enters the hash text of its stage's tasks.
enum class HashRule {
  always,          // key=value whenever the key applies
  unless_default,  // only when the value differs from the default (a key added later: the
                   // hashes of cases without it, and so the stored results, stay)
  never,           // does not change the result (threads, intervals, checkpoints)
};

/// What the documentation of a key says: everything but how it is bound to a Config.
struct KeyDoc {
  std::string name;   // within its table: "cfl", "implicit.newton_krylov"
  KeyType type = KeyType::number;
  bool required = false;
  Bounds valid;                            // number, integer, numbers
  std::optional<Recommended> recommended;  // valid but doubtful outside it (a warning)
  std::vector<std::string> choices;        // choice
  std::string unit;          // "D", "deg", "Pa", "K", "D/c∞", "" (none)
  std::string default_text;  // as the README shows it ("0.8", "= length", "required")
  std::string applies;       // when it applies ("" always; `steady_method = "implicit"`)
  std::string range_note;    // what the range adds to `valid` ("and < length")
  std::string doc;           // what the key means
  bool zero_is_off = false;  // 0 turns the feature off: no range or recommendation applies to it
  HashRule hash = HashRule::always;
};

/// The text of a hash's entries: prefix, then key=value joined by `separator` (and after
/// the last one too when `terminated`).
struct HashForm {
  std::string prefix;                 // "solver "
  std::string separator = "\n";
  bool terminated = true;             // "a=1\nb=2\n" rather than "a=1\nb=2"
  std::string true_text = "true", false_text = "false";
};

/// An old key name and where the key is now: reading the old one is an error that names
/// the new one.
struct RenamedKey {
  std::string old_name;  // "loads_tolerance", "max_steps"
  std::string new_name;  // "[{table}.explicit] cfl": where to write it, {table} the table's path
};

/// The keys that moved into the sub-table `sub` of their table: (old name, name there).
std::vector<RenamedKey> moved_into(const std::string& sub, const std::vector<std::pair<std::string, std::string>>& keys);
/// The keys that moved into the sub-table `sub`, their names unchanged.
std::vector<RenamedKey> moved_into(const std::string& sub, std::initializer_list<const char*> keys);

/// A number as hash texts write it (17 significant digits: every double distinct).
std::string hash_number(double value);
/// "[0.01, 2]", "(0, 45)", "> 0", "≥ 1", "|v| in [1e-05, 1]": the README's form.
std::string range_text(const Bounds& bounds, KeyType type);
/// "rec. ≤ 1 (the explicit schemes are unstable above ...)"; "" when none.
std::string recommended_text(const Recommended& recommended);
/// The README's form of a default value ("0.8", "true", "\"knp\"", "[2, 0]").
std::string default_value_text(const KeyValue& value);

template <class Config>
class Key {
 public:
  using Predicate = std::function<bool(const Config&)>;

  KeyDoc doc;
  std::function<KeyValue(const Config&)> get;
  std::function<void(Config&, const KeyValue&)> set;
  Predicate applies_if;  // empty: always applies
  Predicate hashed_if;   // empty: when it applies (HashRule::always) or differs from the default
  std::function<std::string(const Config&)> hash_value;  // empty: the value as hash texts write it
  std::function<std::optional<KeyValue>(const Config&)> fallback;  // default set from keys read before
  std::string hash_key;  // name in the hash text; "" = the name's last part
  int phase = 0;         // read after the keys of lower phases (those its default or applicability reads)

  // ---- declarations ----
  // A member pointer stands for the reference to that member of the Config.
  static Key number(std::string name, double Config::*member) { return number(std::move(name), member_ref(member)); }
  template <class T>
  static Key integer(std::string name, T Config::*member) {
    return integer<T>(std::move(name), member_ref(member));
  }
  static Key boolean(std::string name, bool Config::*member) { return boolean(std::move(name), member_ref(member)); }
  static Key number(std::string name, std::function<double&(Config&)> ref) {
    Key k(std::move(name), KeyType::number);
    k.get = [ref](const Config& c) { return KeyValue(ref(const_cast<Config&>(c))); };
    k.set = [ref](Config& c, const KeyValue& v) { ref(c) = std::get<double>(v); };
    return k;
  }
  template <class T>
  static Key integer(std::string name, std::function<T&(Config&)> ref) {
    Key k(std::move(name), KeyType::integer);
    k.get = [ref](const Config& c) { return KeyValue(static_cast<std::int64_t>(ref(const_cast<Config&>(c)))); };
    k.set = [ref](Config& c, const KeyValue& v) { ref(c) = static_cast<T>(std::get<std::int64_t>(v)); };
    return k;
  }
  static Key boolean(std::string name, std::function<bool&(Config&)> ref) {
    Key k(std::move(name), KeyType::boolean);
    k.get = [ref](const Config& c) { return KeyValue(ref(const_cast<Config&>(c))); };
    k.set = [ref](Config& c, const KeyValue& v) { ref(c) = std::get<bool>(v); };
    return k;
  }
  static Key text(std::string name, std::string Config::*member) {
    Key k(std::move(name), KeyType::text);
    k.get = [member](const Config& c) { return KeyValue(c.*member); };
    k.set = [member](Config& c, const KeyValue& v) { c.*member = std::get<std::string>(v); };
    return k;
  }
  static Key numbers(std::string name, std::function<std::vector<double>&(Config&)> ref) {
    Key k(std::move(name), KeyType::numbers);
    k.get = [ref](const Config& c) { return KeyValue(ref(const_cast<Config&>(c))); };
    k.set = [ref](Config& c, const KeyValue& v) { ref(c) = std::get<std::vector<double>>(v); };
    return k;
  }
  /// One of `names`, stored as the enum they map to.
  template <class Enum>
  static Key choice(std::string name, std::function<Enum&(Config&)> ref,
                    std::vector<std::pair<std::string, Enum>> names) {
    std::vector<std::string> list;
    for (const auto& n : names) list.push_back(n.first);
    return choice_text(
        std::move(name), std::move(list),
        [ref, names](const Config& c) {
          const Enum e = ref(const_cast<Config&>(c));
          for (const auto& [text, value] : names)
            if (value == e) return text;
          return std::string();
        },
        [ref, names](Config& c, const std::string& text) {
          for (const auto& [t, value] : names)
            if (t == text) ref(c) = value;
        });
  }
  template <class Enum>
  static Key choice(std::string name, Enum Config::*member, std::vector<std::pair<std::string, Enum>> names) {
    return choice<Enum>(std::move(name), member_ref(member), std::move(names));
  }
  /// One of `names`, read and written through functions (a choice kept in several fields).
  static Key choice_text(std::string name, std::vector<std::string> names,
                         std::function<std::string(const Config&)> getter,
                         std::function<void(Config&, const std::string&)> setter) {
    Key k(std::move(name), KeyType::choice);
    k.doc.choices = std::move(names);
    k.get = [getter](const Config& c) { return KeyValue(getter(c)); };
    k.set = [setter](Config& c, const KeyValue& v) { setter(c, std::get<std::string>(v)); };
    return k;
  }

  // ---- attributes (chained) ----
  Key&& range(Bounds b, std::string note = {}) && {
    doc.valid = b;
    doc.range_note = std::move(note);
    return std::move(*this);
  }
  Key&& recommend(Recommended r) && {
    doc.recommended = std::move(r);
    return std::move(*this);
  }
  /// 0 turns the feature off: it is accepted and never warned about.
  Key&& off_at_zero() && {
    doc.zero_is_off = true;
    return std::move(*this);
  }
  Key&& unit(std::string u) && {
    doc.unit = std::move(u);
    return std::move(*this);
  }
  Key&& describe(std::string d) && {
    doc.doc = std::move(d);
    return std::move(*this);
  }
  Key&& shown_default(std::string d) && {
    doc.default_text = std::move(d);
    return std::move(*this);
  }
  Key&& required() && {
    doc.required = true;
    doc.default_text = "required";
    return std::move(*this);
  }
  Key&& hash(HashRule rule) && {
    doc.hash = rule;
    return std::move(*this);
  }
  /// In the hash text when `p` holds (instead of when the key applies).
  Key&& hash_when(Predicate p) && {
    hashed_if = std::move(p);
    return std::move(*this);
  }
  Key&& hash_text(std::function<std::string(const Config&)> f) && {
    hash_value = std::move(f);
    return std::move(*this);
  }
  /// The key's name in the hash text, when it differs from the case file's (a key that
  /// moved keeps its old hash name, so the stored results of cases that used it stay).
  Key&& hash_name(std::string name) && {
    hash_key = std::move(name);
    return std::move(*this);
  }
  /// Read only when `p` holds on the keys read before (a lower `phase`); given when it
  /// does not, the key is an error naming `condition`.
  Key&& only_when(Predicate p, std::string condition, int read_phase) && {
    applies_if = std::move(p);
    doc.applies = std::move(condition);
    phase = read_phase;
    return std::move(*this);
  }
  /// The default, when it depends on keys read before (a lower `phase`).
  Key&& default_from(std::function<std::optional<KeyValue>(const Config&)> f, int read_phase) && {
    fallback = std::move(f);
    phase = std::max(phase, read_phase);
    return std::move(*this);
  }

  bool applies(const Config& c) const { return !applies_if || applies_if(c); }

 private:
  Key(std::string name, KeyType type) {
    doc.name = std::move(name);
    doc.type = type;
  }
  template <class T>
  static std::function<T&(Config&)> member_ref(T Config::*member) {
    return [member](Config& c) -> T& { return c.*member; };
  }
};

/// The keys of one case-file table, in the order of its hash text.
template <class Config>
struct KeyTable {
  std::string section;  // "solver", "motion.<name>"
  std::vector<Key<Config>> keys;
  HashForm form{};
  std::vector<RenamedKey> renamed{};
};

namespace detail {
/// Reads one key's value from its (sub-)table; nullopt when absent.
std::optional<KeyValue> read_value(Section& table, std::string_view leaf, const KeyDoc& doc);
/// The (sub-)table of a dotted name and its last part: ("implicit", "newton_krylov").
std::pair<std::string, std::string> split_name(const std::string& name);
/// Throws the error for a key given where it does not apply.
[[noreturn]] void fail_not_applying(Section& table, std::string_view leaf, const KeyDoc& doc);
/// Throws the error for a renamed key that the table holds, if any.
void refuse_renamed(const Section& section, const std::vector<RenamedKey>& renamed);
/// A value as hash texts write it.
std::string value_text(const KeyValue& value, const HashForm& form);
}  // namespace detail

/// Reads `section` into `c` (whose values are the defaults of absent keys): every key of
/// the table, in phase order, then rejects keys the table does not declare.
template <class Config>
void read_keys(Section section, const KeyTable<Config>& table, Config& c) {
  detail::refuse_renamed(section, table.renamed);
  std::vector<std::pair<std::string, Section>> subs;
  auto table_of = [&](const std::string& sub) -> Section& {
    if (sub.empty()) return section;
    for (auto& [name, s] : subs)
      if (name == sub) return s;
    subs.emplace_back(sub, section.sub(sub));
    return subs.back().second;
  };
  int last_phase = 0;
  for (const Key<Config>& k : table.keys) last_phase = std::max(last_phase, k.phase);
  for (int phase = 0; phase <= last_phase; ++phase)
    for (const Key<Config>& k : table.keys) {
      if (k.phase != phase) continue;
      const auto [sub, leaf] = detail::split_name(k.doc.name);
      Section& s = table_of(sub);
      if (!k.applies(c)) {
        // A name may be declared more than once, for exclusive cases (the `rate` of each
        // motion type): it is an error only when none of them applies.
        const bool other_applies = std::any_of(table.keys.begin(), table.keys.end(), [&](const Key<Config>& o) {
          return &o != &k && o.doc.name == k.doc.name && o.applies(c);
        });
        if (s.has(leaf) && !other_applies) detail::fail_not_applying(s, leaf, k.doc);
        continue;
      }
      if (std::optional<KeyValue> v = detail::read_value(s, leaf, k.doc)) k.set(c, *v);
      else if (k.fallback)
        if (std::optional<KeyValue> d = k.fallback(c)) k.set(c, *d);
    }
  for (auto& [name, s] : subs) s.finish();
  section.finish();
}

/// A Config with its defaults, read from `section`.
template <class Config>
Config read_config(Section section, const KeyTable<Config>& table) {
  Config c;
  read_keys(std::move(section), table, c);
  return c;
}

/// The hash text of `c`: its entries in declaration order, without the keys in `leave_out`.
template <class Config>
std::string canonical_text(const KeyTable<Config>& table, const Config& c, const std::set<std::string>& leave_out = {}) {
  static const Config defaults{};
  std::string out = table.form.prefix;
  bool first = true;
  for (const Key<Config>& k : table.keys) {
    if (leave_out.count(k.doc.name)) continue;
    if (k.doc.hash == HashRule::never) continue;
    if (k.hashed_if ? !k.hashed_if(c) : !k.applies(c)) continue;
    const KeyValue v = k.get(c);
    if (k.doc.hash == HashRule::unless_default && v == k.get(defaults)) continue;
    const std::string key = k.hash_key.empty() ? detail::split_name(k.doc.name).second : k.hash_key;
    if (!first && !table.form.terminated) out += table.form.separator;
    out += key + "=" + (k.hash_value ? k.hash_value(c) : detail::value_text(v, table.form));
    if (table.form.terminated) out += table.form.separator;
    first = false;
  }
  return out;
}

/// The documentation of every key, with the Config's default where a key shows none of
/// its own.
template <class Config>
std::vector<KeyDoc> key_docs(const KeyTable<Config>& table) {
  const Config defaults{};
  std::vector<KeyDoc> out;
  for (const Key<Config>& k : table.keys) {
    KeyDoc d = k.doc;
    if (d.default_text.empty()) {
      std::optional<KeyValue> v;
      if (k.fallback) v = k.fallback(defaults);
      d.default_text = default_value_text(v ? *v : k.get(defaults));
    }
    out.push_back(std::move(d));
  }
  return out;
}

/// The README's table of keys: | key | type | default | applies | range and meaning |.
std::string key_table_markdown(const std::vector<KeyDoc>& docs);

}  // namespace dynstab
