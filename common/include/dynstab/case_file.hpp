// Checked reading of TOML case files.
//
// A CaseFile is the parsed file; each stage reads its own table through a Section, which
// checks types and ranges as values are read and, on finish(), rejects every key that was
// not read. Every error names the file, the dotted key and what was expected:
//
//   cases/x.toml: geometry.diameter = -1: expected a number > 0
//
// Usage in a stage:
//   Section s = case_file.section("geometry");
//   cfg.diameter = s.number("diameter", 1.0, Bounds::positive());
//   cfg.fin_set = s.choice("fin_set", FinSet::plus, {{"+", FinSet::plus}, {"x", FinSet::cross}});
//   s.finish();
//
// A value inside its valid range but outside a recommended one is read and recorded as a
// warning that names the file, the key, the value and why (CaseFile::warnings()):
//
//   cfg.rate = s.number("rate", 0.01, Bounds::magnitude_in(1e-5, 1.0),
//                       Recommended::at_most(0.05, "the roll damping is no longer linear in p*"));
//   cases/x.toml: motion.crrm.rate = 0.2: above 0.05, the roll damping is no longer linear in p*
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "dynstab/errors.hpp"

namespace dynstab {

/// Interval a number must lie in; open or closed at either end, unbounded by default.
/// With `magnitude`, the interval bounds |value| (a signed rate that must not be ~0).
struct Bounds {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  bool magnitude = false;

  static Bounds positive() { return {0.0, 1e308, true, false}; }
  static Bounds non_negative() { return {0.0, 1e308, false, false}; }
  static Bounds at_least(double a) { return {a, 1e308, false, false}; }
  static Bounds above(double a) { return {a, 1e308, true, false}; }
  static Bounds closed(double a, double b) { return {a, b, false, false}; }
  static Bounds open(double a, double b) { return {a, b, true, true}; }
  static Bounds left_open(double a, double b) { return {a, b, true, false}; }
  /// a <= |v| <= b, either sign.
  static Bounds magnitude_in(double a, double b) { return {a, b, false, false, true}; }

  bool contains(double v) const;
  /// "a number > 0", "a number in (0, 45)", "a number of magnitude in [1e-05, 1]", ...
  std::string describe(std::string_view what = "a number") const;
};

/// The range a value should lie in to mean what its key says (a linear derivative, a
/// resolved transient, ...), with why a value below or above it is doubtful. A value
/// outside it but inside the valid Bounds is read and gives a CaseWarning.
struct Recommended {
  Bounds range;
  std::string why_below;  // "the damping term is under 1 % of the response"
  std::string why_above;  // "the roll damping is no longer linear in p*"

  static Recommended at_most(double hi, std::string why) { return {{-1e308, hi}, "", std::move(why)}; }
  static Recommended at_least(double lo, std::string why) { return {{lo, 1e308}, std::move(why), ""}; }
  static Recommended within(double lo, double hi, std::string why_below, std::string why_above) {
    return {{lo, hi}, std::move(why_below), std::move(why_above)};
  }
  /// |v| <= hi, either sign.
  static Recommended magnitude_at_most(double hi, std::string why) {
    return {{0.0, hi, false, false, true}, "", std::move(why)};
  }
  /// Why `v` is outside the range ("above 0.05, the roll damping ..."); "" when inside.
  std::string judge(double v) const;
};

/// A valid but doubtful value of a case file: printed once when the case is loaded.
struct CaseWarning {
  std::string file;    // as in errors ("cases/x.toml", "cases/x.toml [member x-mach0.5]")
  std::string key;     // dotted ("motion.crrm.rate")
  double value = 0.0;
  std::string reason;  // "above 0.05, the roll damping is no longer linear in p*"
  /// "cases/x.toml: motion.crrm.rate = 0.2: above 0.05, the roll damping ..."
  std::string message() const;
};

/// A number as case-file errors print it (12 significant digits: -0.1, 1e-05, 2.8356).
std::string format_number(double value);

/// Throws InputError "where: section.key = value: expected <what>", the form of
/// Section::fail, for checks made after reading (a value against another key).
[[noreturn]] void fail_value(const std::string& where, std::string_view section, std::string_view key,
                             double value, std::string_view expected);

struct SectionData;  // the TOML table behind a Section (hidden so toml++ stays in one file)
using WarningList = std::vector<CaseWarning>;

/// One table of a case file being read. Cheap to copy; keeps the parsed file alive.
class Section {
 public:
  /// Dotted path of this table ("geometry", "motion.harmonic_pitch").
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// True when the table exists in the file (a missing table reads all defaults).
  bool present() const;
  bool has(std::string_view key) const;

  double number(std::string_view key, double fallback, Bounds bounds = {});
  double number(std::string_view key, Bounds bounds = {});  // required
  std::int64_t integer(std::string_view key, std::int64_t fallback, Bounds bounds = {});
  std::int64_t integer(std::string_view key, Bounds bounds = {});  // required
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  std::string string(std::string_view key);  // required
  /// A number or a list of numbers (sweeps). A single number gives a list of one.
  std::vector<double> numbers(std::string_view key, std::vector<double> fallback, Bounds bounds = {});

  /// As above, and a present value outside `recommended` (inside `valid`) is a warning.
  double number(std::string_view key, double fallback, Bounds valid, const Recommended& recommended);
  std::int64_t integer(std::string_view key, std::int64_t fallback, Bounds valid, const Recommended& recommended);
  std::vector<double> numbers(std::string_view key, std::vector<double> fallback, Bounds valid,
                              const Recommended& recommended);

  /// Records a warning for `key` = `value` when it lies outside `recommended`, for checks
  /// made after reading (a value against another key). Returns true when it warned.
  bool warn_outside(std::string_view key, double value, const Recommended& recommended) const;
  /// Records the warning "file: path.key = value: reason". The same key, value and reason
  /// are recorded once however often the table is read.
  void warn(std::string_view key, double value, std::string_view reason) const;

  /// A string that must be one of the listed names; the error lists them.
  template <class Enum>
  Enum choice(std::string_view key, Enum fallback,
              std::initializer_list<std::pair<std::string_view, Enum>> names) {
    if (!has(key)) return fallback;
    const std::string value = string(key);
    for (const auto& [name, e] : names)
      if (name == value) return e;
    std::string list;
    for (const auto& [name, e] : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    fail(key, "one of " + list + ", got \"" + value + "\"");
  }

  /// A nested table (present or not). Reading it marks the key as used.
  Section sub(std::string_view key);
  /// Keys of a nested table of tables, e.g. the motions under [motion].
  std::vector<std::string> keys() const;

  /// Rejects every key of this table that was not read. Call once, after reading.
  void finish() const;

  /// Deterministic text of the whole table (sorted keys), for parameter hashes.
  std::string canonical() const;

  /// Throws InputError "file: path.key: expected <what>".
  [[noreturn]] void fail(std::string_view key, std::string_view expected) const;

 private:
  friend class CaseFile;
  Section(std::shared_ptr<const SectionData> data, std::string file, std::string path,
          std::shared_ptr<WarningList> warnings);
  std::string dotted(std::string_view key) const;

  std::shared_ptr<const SectionData> data_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::vector<std::string>> used_;
  std::shared_ptr<WarningList> warnings_;  // the case file's, shared by all its sections
};

/// One value a sweep gives a key.
using SweepValue = std::variant<double, std::int64_t, bool, std::string>;
/// Text of a sweep value ("1.89", "true", "harmonic").
std::string to_string(const SweepValue& value);

/// One swept key: its path in the case ("flow", "mach") and the values it takes.
struct SweepAxis {
  std::vector<std::string> path;
  std::vector<SweepValue> values;
  std::string dotted() const;
};

/// A parsed case file.
class CaseFile {
 public:
  /// Parses a TOML file. Throws InputError with the line of a syntax error.
  static CaseFile load(const std::filesystem::path& path);
  /// Parses TOML text; `name` stands for the file name in errors.
  static CaseFile parse(std::string_view text, std::string name = "<case>");

  const std::string& file() const { return file_; }
  /// Raw content the case was parsed from (for hashes and copies into the output folder).
  const std::string& text() const { return text_; }

  /// A top-level table; missing tables read as empty (all defaults).
  Section section(std::string_view name) const;
  /// Rejects top-level keys that are not among `known`.
  void check_sections(std::initializer_list<std::string_view> known) const;

  /// The warnings recorded so far by the sections read from this file (and its copies).
  const WarningList& warnings() const { return *warnings_; }

  /// Members a sweep may have unless `[sweep] max_members` says otherwise: each member is
  /// validated up front and gets its own output folder, so a typo such as 200 values on
  /// each of two axes (40 000 runs) must be refused before anything is expanded.
  static constexpr std::int64_t default_max_sweep_members = 2000;

  /// The swept keys of the [sweep] table, which mirrors the case's own tables: every leaf
  /// is a non-empty list of the values the key at the same path takes, e.g.
  ///   [sweep.flow]
  ///   mach = [1.5, 1.89, 2.5]
  /// The key `sweep.mode` ("product", default, or "zip") is returned in `zip`;
  /// `sweep.max_members` (default default_max_sweep_members) caps the member count.
  /// Throws InputError for a leaf that is not a non-empty list of scalars, for lists of
  /// unequal length in zip mode, for a path whose parent is not a table in the case, and
  /// for more members than the cap (counted from the list lengths, before expanding).
  std::vector<SweepAxis> sweep_axes(bool& zip) const;

  /// A copy of this case with the values set at their paths (tables created as needed) and
  /// the [sweep] table removed: one member of a sweep. `member_name` replaces case.name.
  CaseFile with_values(const std::vector<std::pair<std::vector<std::string>, SweepValue>>& values,
                       const std::string& member_name) const;

 private:
  std::shared_ptr<const SectionData> root_;
  std::string file_;
  std::string text_;
  std::shared_ptr<WarningList> warnings_ = std::make_shared<WarningList>();
};

}  // namespace dynstab
