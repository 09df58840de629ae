// Malformed case files, as a new user writes them, made from the shipped cases by a seeded
// generator: wrong types, values out of range (0, negatives, ±inf, nan, huge and tiny),
// empty and huge strings, unknown keys and sections, duplicate keys, broken syntax, random
// bytes, deep nesting, path-traversal and absolute names, empty, huge and invalid sweeps.
// Each must be refused at load time: an InputError (exit status 2) whose message names the
// file and, where there is one, the key; never a crash or an "internal error", and nothing
// written anywhere but the scratch output folder (which stays absent: nothing runs).
//
// Every variant is loaded in-process (dynstab::app::load_case, as `dynstab run` does), and
// a deterministic sample also through `dynstab run FILE --dry-run --out <scratch>/out`, two
// at a time, for the exit status and the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "case.hpp"
#include "dynstab/atomic_file.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using dynstab::InputError;

namespace {

const fs::path source_dir = DYNSTAB_SOURCE_DIR;
const std::string exe = std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab";

struct Variant {
  std::string category;  // range, type, unknown, duplicate, syntax, bytes, nesting, name, sweep
  std::string label;     // what was changed, for failure messages
  std::string text;      // the case file
  std::string key;       // dotted key the message must name ("": a syntax error, the file only)
  bool through_exe = false;
  fs::path path;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

bool is_header(const std::string& line) { return !line.empty() && line.front() == '['; }

/// `text` with `key = value` in table [table]: replaced where the key is, else added under
/// the table's header, else a new table at the end.
std::string set_key(const std::string& text, const std::string& table, const std::string& key,
                    const std::string& value) {
  std::vector<std::string> lines = lines_of(text);
  const std::string header = "[" + table + "]";
  auto h = std::find(lines.begin(), lines.end(), header);
  if (h == lines.end()) return text + "\n" + header + "\n" + key + " = " + value + "\n";
  for (auto it = h + 1; it != lines.end() && !is_header(*it); ++it) {
    const std::string& l = *it;
    if (l.rfind(key, 0) == 0 && l.find_first_not_of(' ', key.size()) != std::string::npos &&
        l[l.find_first_not_of(' ', key.size())] == '=') {
      *it = key + " = " + value;
      return join(lines);
    }
  }
  lines.insert(h + 1, key + " = " + value);
  return join(lines);
}

bool has_table(const std::string& text, const std::string& table) {
  const auto lines = lines_of(text);
  return std::find(lines.begin(), lines.end(), "[" + table + "]") != lines.end();
}

/// The shipped case without its store (a copy in the scratch folder must not reach the
/// repository's result store) and without comments.
std::string shipped(const std::string& name) {
  std::string out;
  for (const auto& l : lines_of(dynstab::read_file(source_dir / "cases" / name)))
    if (l.rfind("store", 0) != 0 && l.rfind("#", 0) != 0) out += l + "\n";
  return out;
}

/// Entries under `dir` (recursive or its top level only), as relative paths.
std::set<std::string> listing(const fs::path& dir, bool recursive) {
  std::set<std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec))
      out.insert(fs::relative(it->path(), dir, ec).string());
  } else {
    for (const auto& e : fs::directory_iterator(dir, ec)) out.insert(e.path().filename().string());
  }
  return out;
}

std::vector<std::string> added(const std::set<std::string>& before, const std::set<std::string>& after) {
  std::vector<std::string> out;
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::back_inserter(out));
  return out;
}

/// The generator: every variant is fixed by the seed.
class Generator {
 public:
  explicit Generator(fs::path scratch) : scratch_(std::move(scratch)) {}

  std::vector<Variant> all() {
    ranges();
    types();
    unknown_keys();
    duplicates();
    syntax();
    random_bytes();
    nesting();
    names();
    sweeps();
    return std::move(out_);
  }

 private:
  std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }  // portable, unlike distributions

  void add(const std::string& category, const std::string& label, const std::string& text, const std::string& key) {
    out_.push_back({category, label, text, key, false, {}});
  }

  /// Each bad value of `key` in [table] of `base`.
  void bad_values(const std::string& base, const std::string& table, const std::string& key,
                  std::initializer_list<const char*> values, const std::string& category = "range") {
    for (const char* v : values)
      add(category, table + "." + key + " = " + std::string(v).substr(0, 40), set_key(base, table, key, v),
          table + "." + key);
  }

  void ranges() {
    const std::string q = shipped("quickstart.toml");
    const std::string g = "geometry", m = "mesh", f = "flow", s = "solver", hp = "motion.harmonic_pitch",
                      cr = "motion.crrm", d = "derive";
    bad_values(q, g, "diameter_m", {"0", "-0.03", "1e-300", "0.0009", "11", "1e300", "inf", "nan"});
    bad_values(q, g, "length", {"0", "-10", "0.5", "101", "1e300", "nan", "inf"});
    bad_values(q, g, "nose_half_angle_deg", {"0", "-10", "45", "90", "1e-300", "nan", "inf"});
    bad_values(q, g, "nose_tip_radius", {"-0.004", "0.6", "1e300", "nan"});
    bad_values(q, g, "fin_count", {"-1", "1", "17", "1000000", "9223372036854775807", "-9223372036854775808"});
    bad_values(q, g, "fin_chord", {"0", "-1", "0.01", "11", "1e300", "nan"});
    bad_values(q, g, "fin_span", {"0", "-1", "0.01", "11", "1e300", "1e-300", "nan"});
    bad_values(q, g, "fin_le_radius", {"-0.1", "0.5", "1e300", "nan"});
    bad_values(q, g, "fin_te_thickness", {"0", "-0.1", "1.5", "1e-300", "1e300", "nan"});
    bad_values(q, g, "fin_te_station", {"0", "-5", "11", "1e300", "nan"});
    bad_values(q, g, "cg_x", {"0", "-1", "10", "11", "1e300", "nan", "inf"});

    bad_values(q, m, "level", {"-1", "6", "100", "1000000"});
    bad_values(q, m, "farfield_radius", {"0", "-45", "0.5", "1", "1001", "1e300", "nan"});
    bad_values(q, m, "downstream_length", {"0", "-90", "5", "2001", "1e300", "nan"});
    bad_values(q, m, "max_growth", {"0", "1", "2.5", "1e300", "nan"});
    bad_values(q, m, "wall_spacing", {"0", "-0.035", "1e-300", "1e-6", "3", "1e300", "nan"});
    bad_values(q, m, "nose_tip_spacing", {"0", "1e-300", "nan"});
    bad_values(q, m, "junction_spacing", {"0", "1e300"});
    bad_values(q, m, "fin_le_spacing", {"0", "-1"});
    bad_values(q, m, "fin_te_spacing", {"1e-300"});
    bad_values(q, m, "fin_tip_spacing", {"0"});
    bad_values(q, m, "fin_surface_spacing", {"1e-300", "nan"});
    bad_values(q, m, "base_spacing", {"0", "inf"});
    bad_values(q, m, "body_max_spacing", {"0", "1e-300", "1e300", "0.001"});
    bad_values(q, m, "wake_max_spacing", {"-1", "0.001", "1e300", "nan"});
    bad_values(q, m, "azimuthal_cells", {"0", "7", "4097", "1000000000"});
    bad_values(q, m, "fin_thickness_cells", {"0", "65", "-3"});

    bad_values(q, f, "mach", {"0", "-1.89", "1e-300", "0.1", "0.29", "6.5", "1e18", "1e300", "inf", "-inf", "nan"});
    bad_values(q, f, "alpha_deg", {"91", "-91", "1e300", "inf", "nan"});
    bad_values(q, f, "phi_deg", {"361", "-361", "1e300", "nan"});
    bad_values(q, f, "pressure_pa", {"0", "-101325", "0.5", "1e8", "1e300", "nan"});
    bad_values(q, f, "temperature_k", {"0", "-273.15", "15", "2500", "1e300", "nan"});
    bad_values(q, f, "gamma", {"0", "1", "1.01", "1.7", "3", "nan"});

    const std::string se = "solver.explicit", si = "solver.implicit";
    bad_values(q, se, "cfl", {"0", "-0.8", "1e-300", "0.001", "3", "nan"});
    bad_values(q, s, "max_iterations", {"0", "-1", "100000000", "9223372036854775807"});
    bad_values(q, s, "residual_drop", {"1", "-1e-3", "2", "nan", "inf"});
    bad_values(q, s, "load_tolerance", {"-1", "2", "1e300", "nan"});
    bad_values(q, s, "load_window", {"0", "-20", "100000000"});
    bad_values(q, s, "freeze_limiter_drop", {"1", "-1e-5", "nan"});
    bad_values(q, si, "newton_krylov", {"-1", "201", "100000"});
    bad_values(q, si, "newton_krylov_drop", {"0", "1", "-0.1", "nan"});
    bad_values(q, si, "newton_krylov_after", {"0", "100000000"});
    bad_values(q, si, "lusgs_block_cells", {"-1", "10000000000"});
    bad_values(q, si, "lusgs_line_aspect", {"0.5", "1", "-2", "1e300", "nan"});
    bad_values(q, s, "threads", {"-1", "4097"});
    bad_values(q, s, "output_interval", {"0", "-1", "100000000000"});
    bad_values(q, s, "print_interval", {"0", "100000000000"});
    bad_values(q, s, "checkpoint_minutes", {"-1", "1e300", "nan"});
    add("range", "no convergence criterion", set_key(set_key(q, s, "residual_drop", "0"), s, "load_tolerance", "0"),
        "solver.residual_drop");

    bad_values(q, hp, "alpha0_deg", {"91", "-100", "nan"});
    bad_values(q, hp, "amplitude_deg", {"0", "-1", "1e-300", "1e-4", "46", "1e300", "nan"});
    bad_values(q, hp, "reduced_frequency", {"0", "-0.1", "1e-300", "1e-6", "2.5", "1e300", "inf", "nan"});
    bad_values(q, hp, "periods", {"0", "-2", "1e-300", "0.001", "101", "1e300", "nan"});
    bad_values(q, hp, "phi_deg", {"400", "nan"});
    bad_values(q, hp, "roll_rate", {"1e-300", "1e-6", "2", "-5", "nan"});
    const std::string hp_ts = hp + ".time_spectral";
    bad_values(q, hp_ts, "instances", {"4", "1", "33", "0"});
    bad_values(q, hp_ts, "max_iterations", {"0", "-1", "10000000"});
    bad_values(q, hp_ts, "residual_drop", {"0", "1", "nan"});
    bad_values(q, hp_ts, "load_tolerance", {"0", "-1e-5", "2", "nan"});
    bad_values(q, hp, "frames", {"0", "-1", "10001", "100000000"});
    bad_values(q, hp, "checkpoint_minutes", {"-1", "1e7"});
    add("range", "alpha0 + amplitude > 90", set_key(set_key(q, hp, "alpha0_deg", "60"), hp, "amplitude_deg", "40"),
        hp + ".amplitude_deg");

    bad_values(q, cr, "alpha_deg", {"91", "nan"});
    bad_values(q, cr, "roll_angle_deg", {"0", "-30", "1e-300", "0.01", "3601", "1e300", "inf", "nan"});
    bad_values(q, cr, "rate", {"0", "1e-300", "-1e-300", "1e-6", "2", "-1.5", "1e300", "nan", "[]", "[0.02, 0]",
                               "[0.02, 1e300]"});
    bad_values(q, cr, "phi_start_deg", {"1000", "nan"});
    bad_values(q, cr + ".rotating_frame", "max_iterations", {"0"});
    bad_values(q, cr + ".rotating_frame", "load_tolerance", {"1e300"});
    const std::string explicit_roll = set_key(q, cr, "method", "\"explicit\"");
    bad_values(explicit_roll, cr + ".explicit", "cfl", {"0", "1e-300", "3"});
    bad_values(explicit_roll, cr + ".explicit", "time_step", {"0", "1e-300", "1e-9", "5", "1e300"});
    bad_values(set_key(q, hp, "method", "\"dual_time\""), hp + ".dual_time", "steps_per_period",
               {"0", "7", "1e300", "1e7"});

    bad_values(q, d + ".harmonic", "skip_periods", {"-1", "101"});
    bad_values(q, d + ".harmonic", "max_periods", {"-1", "1000"});
    bad_values(q, d + ".cprm", "alpha_deg", {"91", "nan"});
    bad_values(q, d + ".cprm", "tangent_half_width_deg", {"0", "1e-300", "11"});
    bad_values(q, d + ".roll", "skip_periods", {"-1", "161"});
    bad_values(q, d + ".roll", "skip_deg", {"-1", "3601"});
    bad_values(q, d, "static_last_rows", {"0", "2000000"});
    bad_values(q, d, "cg_stations", {"-1", "101", "nan", "[5.5, 1e300]", "[]"});

    // The table cases: a constant pitch rate (dual time), rolls, a sweep of k, a zip sweep.
    const std::string pitch = shipped("table_4_5_pitch_rate.toml");
    if (has_table(pitch, "motion.cprm")) {
      const std::string c = "motion.cprm";
      bad_values(pitch, c, "rate", {"0", "1e-300", "-0.001", "5", "[0.001, 1e300]", "[0.001, 0]", "[0.001, -0.002]"});
      bad_values(pitch, c, "alpha_end_deg", {"-4.0", "-3.999", "100", "nan"});
      add("range", "alpha_start_deg = alpha_end_deg", set_key(pitch, c, "alpha_start_deg", "0.0"), c + ".alpha_end_deg");
      bad_values(pitch, c + ".dual_time", "steps_per_degree", {"0", "1e-300", "0.001", "1e5", "nan"});
    }
    const std::string roll = shipped("table_4_6_roll_rate.toml");
    if (has_table(roll, "motion.crrm")) bad_values(roll, "motion.crrm", "rate", {"[0.001, 0]", "[1e-300]", "[2.0]"});
    const std::string k = shipped("table_4_3_reduced_frequency.toml");
    if (has_table(k, "sweep.motion.harmonic_pitch"))
      for (const char* v : {"[0.001, 0, 0.1]", "[1e300]", "[-0.1]", "[nan]"})
        add("range", std::string("swept reduced_frequency = ") + v,
            set_key(k, "sweep.motion.harmonic_pitch", "reduced_frequency", v), "motion.harmonic_pitch.reduced_frequency");
    const std::string zip = shipped("table_4_11_pitch_damping_alpha.toml");
    if (has_table(zip, "sweep.flow")) {
      add("sweep", "zip of unequal lists", set_key(zip, "sweep.flow", "alpha_deg", "[0.0, 5.0]"), "sweep.");
      add("range", "swept alpha out of range", set_key(zip, "sweep.flow", "alpha_deg", "[0.0, 5.0, 10.0, 15.0, 95.0]"),
          "flow.alpha_deg");
    }
  }

  void types() {
    const std::string q = shipped("quickstart.toml");
    const std::pair<std::string, std::string> number_keys[] = {
        {"flow", "mach"}, {"geometry", "diameter_m"}, {"geometry", "cg_x"}, {"motion.harmonic_pitch", "periods"},
        {"motion.crrm", "roll_angle_deg"}};
    for (const auto& [table, key] : number_keys)
      bad_values(q, table, key, {"\"1.89\"", "true", "1979-05-27", "07:32:00", "[\"1\"]", "{ v = 1.89 }", "\"\""},
                 "type");
    bad_values(q, "mesh", "level", {"1.5", "\"1\"", "true", "[1]"}, "type");
    bad_values(q, "solver", "max_iterations", {"1e3", "\"1000\""}, "type");
    bad_values(q, "motion.crrm", "rate", {"\"fast\"", "[\"0.02\"]", "[[0.02]]", "{ p = 0.02 }"}, "type");
    bad_values(q, "motion.harmonic_pitch", "frames", {"2.0", "\"8\""}, "type");
    bad_values(q, "motion.harmonic_pitch", "method", {"1", "\"\"", "\"spectral\""}, "type");
    bad_values(q, "motion.harmonic_pitch", "type", {"3", "\"harmonic\""}, "type");
    bad_values(q, "case", "name", {"5", "[\"a\"]", "true"}, "type");
    bad_values(q, "case", "description", {"3.5", "{ a = 1 }"}, "type");
    bad_values(q, "case", "store", {"5", "\"\""}, "type");
    bad_values(q, "mesh", "polymesh", {"\"yes\"", "1"}, "type");
    bad_values(q, "solver", "restart", {"1"}, "type");
    bad_values(q, "solver", "limiter", {"\"vanleer\"", "0"}, "type");
    add("type", "a huge string for a choice", set_key(q, "solver", "limiter", "\"" + std::string(10000, 'x') + "\""),
        "solver.limiter");
    add("type", "a huge string for a number", set_key(q, "flow", "mach", "\"" + std::string(1 << 20, '9') + "\""),
        "flow.mach");
    add("type", "motion is a number and a table", "motion = 3\n" + q, "");
    add("type", "derive is a list of tables", q + "\n[[derive]]\nstatic_last_rows = 10\n", "derive");
    add("type", "a method's table is a list of tables",
        q + "\n[[motion.harmonic_pitch.time_spectral]]\ninstances = 5\n", "motion.harmonic_pitch.time_spectral");
  }

  void unknown_keys() {
    const std::string q = shipped("quickstart.toml");
    add("unknown", "unknown section", q + "\n[geometri]\nlength = 10\n", "geometri");
    add("unknown", "unknown section postproc", q + "\n[postproc]\nplots = true\n", "postproc");
    add("unknown", "top-level key", "mach = 1.89\n" + q, "mach");
    add("unknown", "misspelt key", set_key(q, "flow", "mahc", "2.0"), "flow.mahc");
    add("unknown", "misspelt motion key", set_key(q, "motion.crrm", "rat", "0.01"), "motion.crrm.rat");
    add("unknown", "solver key", set_key(q, "solver", "cfl_number", "1"), "solver.cfl_number");
    add("unknown", "nested table", q + "\n[mesh.sub]\na = 1\n", "mesh.sub");
    add("unknown", "derive key", set_key(q, "derive", "foo", "1"), "derive.foo");
    add("unknown", "case key", set_key(q, "case", "nmae", "\"x\""), "case.nmae");
    add("unknown", "swept unknown key", q + "\n[sweep.flow]\nmachh = [1.5, 2.0]\n", "flow.machh");
    add("unknown", "key of another method", set_key(q, "motion.crrm.dual_time", "steps_per_period", "10"),
        "motion.crrm.dual_time.steps_per_period");
    add("unknown", "table of another method", set_key(q, "motion.harmonic_pitch.explicit", "cfl", "0.5"),
        "motion.harmonic_pitch.explicit.cfl");
    add("unknown", "unknown key in a method's table", set_key(q, "motion.harmonic_pitch.time_spectral", "instance", "5"),
        "motion.harmonic_pitch.time_spectral.instance");
    add("unknown", "unknown method table", q + "\n[solver.implicitt]\nnewton_krylov = 10\n", "solver.implicitt");
    // Keys under their old names: refused, naming the new place.
    add("unknown", "old name max_steps", set_key(q, "solver", "max_steps", "300"), "solver.max_steps");
    add("unknown", "old name solver.cfl", set_key(q, "solver", "cfl", "0.5"), "solver.explicit] cfl");
    add("unknown", "old name solver.newton_krylov", set_key(q, "solver", "newton_krylov", "10"),
        "solver.implicit] newton_krylov");
    add("unknown", "old name motion instances", set_key(q, "motion.harmonic_pitch", "instances", "5"),
        "motion.harmonic_pitch.time_spectral] instances");
    add("unknown", "old name loads_tolerance", set_key(q, "motion.crrm", "loads_tolerance", "1e-5"),
        "motion.crrm.rotating_frame] load_tolerance");
    add("unknown", "old name motion steps_per_period", set_key(q, "motion.crrm", "steps_per_period", "10"),
        "motion.crrm.steps_per_period");
    add("unknown", "old name roll_window", set_key(q, "derive", "roll_window", "\"revolutions\""), "derive.roll] window");
    add("unknown", "non-ASCII key", set_key(q, "flow", "\"m\xC3\xA4" "ch\"", "2.0"), "flow.m\xC3\xA4" "ch");
    add("unknown", "motion without a type", q + "\n[motion.extra]\nrate = 0.01\n", "motion.extra.type");
    add("unknown", "motion name with a slash", q + "\n[motion.\"a/b\"]\ntype = \"constant_roll_rate\"\n", "motion.a/b");
    add("unknown", "long motion name",
        q + "\n[motion." + std::string(5000, 'm') + "]\ntype = \"constant_roll_rate\"\n", "motion.mmmm");
  }

  void duplicates() {
    const std::string q = shipped("quickstart.toml");
    add("duplicate", "key twice", set_key(q, "flow", "alpha_deg", "0.0\nalpha_deg = 2.0"), "");
    add("duplicate", "table twice", q + "\n[flow]\nmach = 2.0\n", "");
    add("duplicate", "name twice", set_key(q, "case", "name", "\"a\"\nname = \"b\""), "");
    add("duplicate", "dotted key and table", "flow.mach = 2.0\n" + q, "");
    add("duplicate", "motion twice", q + "\n[motion.crrm]\ntype = \"constant_roll_rate\"\n", "");
  }

  void syntax() {
    const std::string q = shipped("quickstart.toml");
    for (const char* line : {"mach = = 1", "mach = 1.89.0", "mach = 1,89", "mach 1.89", "= 1.89", "mach = .5",
                             "mach = 1e", "mach = 1_", "mach = +", "alpha_deg = --1", "alpha_deg = 01",
                             "mach = 0x", "rate = [0.01, ", "name = \"unterminated", "name = 'a\nb'"})
      add("syntax", line, set_key(q, "flow", "mach", "1.89\n" + std::string(line)), "");
    add("syntax", "unclosed header", q + "\n[flow\n", "");
    add("syntax", "header with two brackets", q + "\n[derive]]\n", "");
    add("syntax", "empty header", q + "\n[ ]\n", "");
    // Cut inside the description string: an unterminated string wherever the cut falls.
    const std::size_t open = q.find("description = \"");
    const std::size_t close = q.find('"', open + 15);
    for (int i = 0; i < 12; ++i) {
      const std::size_t cut = open + 15 + pick(static_cast<std::uint32_t>(close - open - 15));
      add("syntax", "cut at byte " + std::to_string(cut), q.substr(0, cut), "");
    }
  }

  void random_bytes() {
    const std::string q = shipped("quickstart.toml");
    const auto lines = lines_of(q);
    for (int i = 0; i < 24; ++i) {
      std::string blob(1 + pick(64), '\0');
      for (char& ch : blob) ch = static_cast<char>(pick(256));
      blob[pick(static_cast<std::uint32_t>(blob.size()))] = static_cast<char>(0xFF);  // never valid UTF-8
      std::vector<std::string> l = lines;
      const std::size_t at = pick(static_cast<std::uint32_t>(l.size()));
      l[at] = l[at].substr(0, pick(static_cast<std::uint32_t>(l[at].size() + 1))) + blob + l[at];
      add("bytes", "random bytes in line " + std::to_string(at + 1), join(l), "");
    }
    for (int i = 0; i < 4; ++i) {
      std::string noise(4096, '\0');
      for (char& ch : noise) ch = static_cast<char>(pick(256));
      noise[pick(4096)] = static_cast<char>(0xFF);
      add("bytes", "a file of random bytes", noise, "");
    }
    add("bytes", "a NUL in a value", set_key(q, "flow", "mach", std::string("1.8\0" "9", 4)), "");
  }

  void nesting() {
    const std::string q = shipped("quickstart.toml");
    add("nesting", "arrays 100000 deep",
        set_key(q, "flow", "deep", std::string(100000, '[') + std::string(100000, ']')), "");
    std::string inline_tables;
    for (int i = 0; i < 10000; ++i) inline_tables += "{ a = ";
    inline_tables += "1" + std::string(10000, '}');
    add("nesting", "inline tables 10000 deep", set_key(q, "flow", "deep", inline_tables), "");
    std::string dotted = "a";
    for (int i = 0; i < 2000; ++i) dotted += ".a";
    add("nesting", "dotted key 2000 deep", set_key(q, "flow", dotted, "1"), "flow.a");
    add("nesting", "table header 2000 deep", q + "\n[flow." + dotted + "]\nx = 1\n", "flow.a");
    add("nesting", "sweep path 2000 deep", q + "\n[sweep.flow." + dotted + "]\nx = [1, 2]\n", "flow.a");
  }

  void names() {
    const std::string q = shipped("quickstart.toml");
    const std::string absolute = (scratch_.parent_path() / "absolute_name").string();
    for (const std::string& name :
         {std::string("../x"), std::string("../../x"), std::string("/tmp/dynstab_fuzz_absolute"), absolute,
          std::string("a/b"), std::string("a\\\\b"), std::string(".."), std::string("."), std::string(".task_index"),
          std::string("-rf"), std::string("x y"), std::string("na\xC3\xAFve"), std::string("a:b"),
          std::string("~/x"), std::string("$HOME"), std::string("C:\\\\x"), std::string("\\u0000x"),
          std::string(101, 'n'), std::string(5000, 'a')})
      add("name", "name = \"" + name.substr(0, 40) + "\"", set_key(q, "case", "name", "\"" + name + "\""), "case.name");
    add("name", "empty store", set_key(q, "case", "store", "\"\""), "case.store");
    std::string twins = q;
    twins.replace(twins.find("[motion.crrm]"), 13, "[motion.Harmonic_Pitch]");
    add("name", "motion names equal ignoring case", twins, "motion.harmonic_pitch");
  }

  void sweeps() {
    const std::string q = shipped("quickstart.toml");
    auto sweep = [&](const std::string& label, const std::string& table, const std::string& key) {
      add("sweep", label, q + "\n" + table, key);
    };
    sweep("empty sweep", "[sweep]\n", "sweep");
    sweep("mode only", "[sweep]\nmode = \"zip\"\n", "sweep");
    sweep("empty list", "[sweep.flow]\nmach = []\n", "sweep.flow.mach");
    sweep("scalar", "[sweep.flow]\nmach = 1.5\n", "sweep.flow.mach");
    sweep("member out of range", "[sweep.flow]\nmach = [1.5, 100]\n", "flow.mach");
    sweep("member of the wrong type", "[sweep.flow]\nmach = [1.5, \"fast\"]\n", "flow.mach");
    sweep("member nan", "[sweep.flow]\nmach = [1.5, nan]\n", "flow.mach");
    sweep("a value twice", "[sweep.flow]\nmach = [1.5, 1.5]\n", "flow.mach");
    sweep("a value twice, written apart", "[sweep.flow]\nmach = [1.5, 1.50]\n", "flow.mach");
    sweep("values equal ignoring case", "[sweep.motion.crrm]\nmethod = [\"explicit\", \"EXPLICIT\"]\n",
          "motion.crrm.method");
    sweep("swept name", "[sweep.case]\nname = [\"a\", \"b\"]\n", "sweep.case.name");
    sweep("swept sweep", "[sweep.sweep]\nx = [1]\n", "sweep.sweep.x");
    sweep("key without a table", "[sweep]\nflow = [1.5]\n", "sweep.flow");
    sweep("unknown mode", "[sweep]\nmode = \"diagonal\"\n[sweep.flow]\nmach = [1.5]\n", "sweep.mode");
    sweep("zip of unequal lists", "[sweep]\nmode = \"zip\"\n[sweep.flow]\nmach = [1.5, 2.0]\nalpha_deg = [0.0]\n",
          "sweep.flow");
    sweep("a table as a value", "[sweep.flow]\nmach = [{ a = 1 }]\n", "sweep.flow.mach");
    sweep("through a value", "[sweep.flow.mach]\nx = [1]\n", "flow.mach");
    add("sweep", "sweep is a number", "sweep = 5\n" + q, "sweep");
    auto list = [](int n, double first, double step) {
      std::string s = "[";
      for (int i = 0; i < n; ++i) s += (i ? ", " : "") + dynstab::format_number(first + step * i);
      return s + "]";
    };
    sweep("20000 members, product", "[sweep.flow]\nmach = " + list(200, 1.0, 0.01) + "\nalpha_deg = " +
                                        list(100, 0.0, 0.1) + "\n", "sweep.max_members");
    sweep("20000 members, zip", "[sweep]\nmode = \"zip\"\n[sweep.flow]\nmach = " + list(20000, 1.0, 1e-4) +
                                    "\nalpha_deg = " + list(20000, 0.0, 1e-3) + "\n", "sweep.max_members");
    sweep("2001 members", "[sweep.flow]\nmach = " + list(2001, 1.0, 1e-3) + "\n", "sweep.max_members");
    sweep("100000 members", "[sweep.flow]\nmach = " + list(100000, 1.0, 1e-5) + "\n", "sweep.max_members");
    std::string twenty_axes = "[sweep.solver]\n";
    for (int i = 0; i < 20; ++i) {
      twenty_axes += 'k';
      twenty_axes += std::to_string(i);
      twenty_axes += " = [1, 2]\n";
    }
    sweep("2^20 members", twenty_axes, "sweep.max_members");
    for (const char* cap : {"0", "-5", "\"many\"", "1.5", "10000000"})
      sweep(std::string("max_members = ") + cap, std::string("[sweep]\nmax_members = ") + cap +
                                                      "\n[sweep.flow]\nmach = [1.5]\n", "sweep.max_members");
    sweep("more members than max_members", "[sweep]\nmax_members = 2\n[sweep.flow]\nmach = [1.5, 2.0, 2.5]\n",
          "sweep.max_members");
    // Member folders: the case name and each swept key and value.
    const std::string long_name = set_key(q, "case", "name", "\"" + std::string(100, 'n') + "\"");
    add("sweep", "member name over 200 characters, a long value",
        long_name + "\n[sweep.motion.crrm]\nmethod = [\"" + std::string(300, 'm') + "\"]\n", "case.name");
    add("sweep", "member name over 200 characters, many keys",
        long_name + "\n[sweep.mesh]\nfin_le_spacing = [0.012]\nfin_te_spacing = [0.02]\nfin_tip_spacing = [0.05]\n"
                    "fin_surface_spacing = [0.02]\njunction_spacing = [0.06]\nnose_tip_spacing = [0.001]\n",
        "case.name");
  }

  fs::path scratch_;
  std::mt19937 rng_{20260611u};
  std::vector<Variant> out_;
};

struct Outcome {
  int status = -1;
  std::string output;
  double wall_s = 0.0;
};

}  // namespace

TEST(CaseFuzz, EveryMalformedCaseIsRefusedWithItsFileAndKeyAndWritesNothing) {
  const auto t0 = std::chrono::steady_clock::now();
  // The scratch folder's parent is this test's alone, so that its listing shows any file a
  // name such as "../x" would have created beside the scratch folder.
  const fs::path parent = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "CaseFuzz";
  fs::remove_all(parent);
  const fs::path scratch = parent / "scratch";
  const fs::path cases = scratch / "cases", out = scratch / "out";
  fs::create_directories(cases);

  std::vector<Variant> variants = Generator(scratch).all();
  std::map<std::string, int> per_category;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    Variant& v = variants[i];
    char stem[64];
    std::snprintf(stem, sizeof stem, "%s_%03zu.toml", v.category.c_str(), i);
    v.path = cases / stem;
    std::ofstream(v.path, std::ios::binary) << v.text;
    ++per_category[v.category];
    // A deterministic sample through the executable: every tenth, every name and nesting
    // variant and the sweeps of many members (paths, sizes and stack depth matter most).
    v.through_exe = i % 10 == 0 || v.category == "name" || v.category == "nesting" ||
                    (v.category == "sweep" && v.label.find("member") != std::string::npos);
  }
  ASSERT_GE(variants.size(), 300u);
  const fs::path runs = source_dir / "runs";
  const auto parent_before = listing(parent, true), runs_before = listing(runs, false),
             cwd_before = listing(fs::current_path(), false);
  const bool tmp_absolute_before = fs::exists("/tmp/dynstab_fuzz_absolute");

  // In-process: every variant.
  for (const Variant& v : variants) {
    try {
      dynstab::app::load_case(v.path, out, nullptr);
      ADD_FAILURE() << v.category << " variant accepted: " << v.label << " (" << v.path.filename().string() << ")";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(v.path.string()), std::string::npos) << v.label << ": the message does not name the file: " << msg;
      if (!v.key.empty()) {
        EXPECT_NE(msg.find(v.key), std::string::npos) << v.label << ": the message does not name " << v.key << ": " << msg;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << v.label << ": not an input error: " << e.what();
    }
  }
  const double in_process_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Through the executable, two at a time.
  std::vector<const Variant*> sample;
  for (const Variant& v : variants)
    if (v.through_exe) sample.push_back(&v);
  std::vector<Outcome> outcomes(sample.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < sample.size();) {
      const auto start = std::chrono::steady_clock::now();
      const auto r = dynstab::test::run_command(exe + " run '" + sample[i]->path.string() + "' --dry-run --out '" +
                                                out.string() + "'");
      outcomes[i] = {r.status, r.output, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  double slowest = 0.0;
  std::string slowest_label;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const Variant& v = *sample[i];
    const Outcome& o = outcomes[i];
    EXPECT_EQ(o.status, 2) << v.label << " (" << v.path.filename().string() << "): " << o.output.substr(0, 2000);
    EXPECT_EQ(o.output.find("internal error"), std::string::npos) << v.label << ": " << o.output.substr(0, 2000);
    EXPECT_NE(o.output.find("dynstab: error: "), std::string::npos) << v.label << ": " << o.output.substr(0, 2000);
    EXPECT_NE(o.output.find(v.path.string()), std::string::npos) << v.label << ": " << o.output.substr(0, 2000);
    if (!v.key.empty()) {
      EXPECT_NE(o.output.find(v.key), std::string::npos) << v.label << ": " << o.output.substr(0, 2000);
    }
    if (o.wall_s > slowest) slowest = o.wall_s, slowest_label = v.label;
    if (v.label.rfind("20000 members", 0) == 0) {
      EXPECT_LT(o.wall_s, 3.0) << v.label;  // process start included
    }
  }

  // Nothing written: not the output folder, not beside the scratch folder, not in runs/
  // or the current directory, not at an absolute name.
  EXPECT_FALSE(fs::exists(out)) << "the output folder was created";
  EXPECT_EQ(added(parent_before, listing(parent, true)), std::vector<std::string>{});
  EXPECT_EQ(added(runs_before, listing(runs, false)), std::vector<std::string>{});
  EXPECT_EQ(added(cwd_before, listing(fs::current_path(), false)), std::vector<std::string>{});
  EXPECT_EQ(fs::exists("/tmp/dynstab_fuzz_absolute"), tmp_absolute_before);

  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  %zu variants (", variants.size());
  for (const auto& [category, n] : per_category) std::printf(" %s %d", category.c_str(), n);
  std::printf(" ), %zu through the executable; in-process %.1f s, all %.1f s; slowest run %.2f s (%s)\n",
              sample.size(), in_process_s, total_s, slowest, slowest_label.c_str());
  if (!HasFailure()) fs::remove_all(parent);
}

TEST(CaseFuzz, ATwentyThousandMemberSweepIsRefusedAtOnceWithItsCount) {
  std::string mach = "[", alpha = "[";
  for (int i = 0; i < 200; ++i) mach += (i ? ", " : "") + dynstab::format_number(1.0 + 0.01 * i);
  for (int i = 0; i < 100; ++i) alpha += (i ? ", " : "") + dynstab::format_number(0.1 * i);
  const std::string text = dynstab::read_file(source_dir / "cases" / "quickstart.toml") +
                           "\n[sweep.flow]\nmach = " + mach + "]\nalpha_deg = " + alpha + "]\n";
  const auto start = std::chrono::steady_clock::now();
  std::string msg;
  try {
    const dynstab::app::Case c = dynstab::app::load_case(dynstab::CaseFile::parse(text, "big.toml"), "big", "");
    dynstab::app::expand_sweep(c);
  } catch (const InputError& e) {
    msg = e.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(msg.find("big.toml: the sweep has 20000 members"), std::string::npos) << msg;
  EXPECT_LT(seconds, 1.0);
}

TEST(CaseFuzz, AnEmptyNameIsTheFileStemAndWarningsArePrintedOnce) {
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "app" / "CaseFuzzNames";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string q = dynstab::read_file(source_dir / "cases" / "quickstart.toml");
  std::ofstream(dir / "my_case.toml") << set_key(q, "case", "name", "\"\"");
  EXPECT_EQ(dynstab::app::load_case(dir / "my_case.toml", "", nullptr).name, "my_case");

  // A roll rate above the linear range in every member of a sweep, and one member's Mach
  // number below the validated range: valid, each warned once (the case's own value under
  // the case file's name, a swept one under its member's).
  const fs::path fast_roll = dir / "fast_roll.toml";
  std::ofstream(fast_roll) << set_key(q, "motion.crrm", "rate", "0.2") + "\n[sweep.flow]\nmach = [0.5, 1.5, 2.5]\n";
  const dynstab::app::Case c = dynstab::app::load_case(fast_roll, dir / "out", nullptr);
  ASSERT_EQ(c.warnings.size(), 2u);
  const bool mach_first = c.warnings[0].key == "flow.mach";
  const dynstab::CaseWarning& mach = c.warnings[mach_first ? 0 : 1];
  const dynstab::CaseWarning& rate = c.warnings[mach_first ? 1 : 0];
  EXPECT_EQ(rate.message(),
            fast_roll.string() + ": motion.crrm.rate = 0.2: above 0.05, the roll damping is no longer linear in p*");
  EXPECT_EQ(mach.key, "flow.mach");
  EXPECT_EQ(mach.file, fast_roll.string() + " [member quickstart-mach0.5]");
  int status = 0;
  const std::string log =
      dynstab::test::run(exe + " run " + fast_roll.string() + " --dry-run --out " + (dir / "out").string(), status);
  EXPECT_EQ(status, 0) << log;
  std::size_t warnings = 0;
  for (std::size_t at = log.find("dynstab: warning: "); at != std::string::npos; at = log.find("dynstab: warning: ", at + 1))
    ++warnings;
  EXPECT_EQ(warnings, 2u) << log;
  EXPECT_NE(log.find("motion.crrm.rate = 0.2: above 0.05, the roll damping is no longer linear in p*"),
            std::string::npos)
      << log;

  // Names that differ only in case are one folder on a case-insensitive file system.
  std::ofstream(dir / "case_collision.toml") << q + "\n[sweep.motion.crrm]\nmethod = [\"explicit\", \"Explicit\"]\n";
  try {
    dynstab::app::load_case(dir / "case_collision.toml", dir / "out", nullptr);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("equal ignoring case"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
