#include "case.hpp"

#include <algorithm>
#include <cctype>
#include <unordered_map>

namespace dynstab::app {

namespace {

bool name_char(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
}

/// Checks a case name (it becomes a folder name); `stem` says that it is the file's stem.
void check_name(Section& meta, const std::string& name, bool stem, std::size_t max_length) {
  const std::string what = stem ? " (the case file's stem \"" + name + "\", as [case] name is not set or empty)" : "";
  const std::string rule =
      "a name of letters, digits, '_', '-' or '.', not starting with '.' or '-', at most " +
      std::to_string(max_length) + " characters (it names the output folder)";
  if (name.size() > max_length)
    meta.fail("name", rule + "; got " + std::to_string(name.size()) + " characters" + what);
  for (char ch : name)
    if (!name_char(ch)) meta.fail("name", rule + what);
  // ".", ".." and ".x" would name runs/ itself, its parent or a hidden folder (such as
  // runs/.task_index); "-x" reads as an option on a command line.
  if (name.empty() || name.front() == '.' || name.front() == '-') meta.fail("name", rule + what);
}

Case load_named_case(CaseFile file, const std::string& default_name, const std::filesystem::path& out_override,
                     std::size_t max_name_length);

/// The [case] table as written.
struct CaseTable {
  std::string name, description, store;
};

const KeyTable<CaseTable>& case_keys() {
  using K = Key<CaseTable>;
  static const KeyTable<CaseTable> table{
      "case",
      {
          K::text("name", &CaseTable::name).shown_default("file stem").hash(HashRule::never)
              .describe("names the output folder `runs/<name>/`; letters, digits, `_`, `-`, `.`, not starting with "
                        "`.` or `-` (no `..`, no path), at most 100 characters; `\"\"` is the file stem. Names "
                        "that differ only in case share a folder on a case-insensitive file system (macOS, "
                        "Windows): the members of one sweep are refused when their folders would, and so is a "
                        "member whose folder name (the case name and each swept key and value) is over 200 "
                        "characters"),
          K::text("description", &CaseTable::description).hash(HashRule::never).describe("free text"),
          K::text("store", &CaseTable::store).shown_default("none").hash(HashRule::never)
              .describe("folder of the result store, relative to the case file (`--store DIR` overrides)"),
      }};
  return table;
}

}  // namespace

std::vector<KeyTableDoc> case_key_tables() {
  return {{"case", key_docs(case_keys())},
          {"geometry", key_docs(geometry::geometry_keys())},
          {"mesh", key_docs(mesher::mesh_keys())},
          {"flow", key_docs(solver::flow_keys())},
          {"solver", key_docs(solver::solver_keys())},
          {"motion", key_docs(motion::motion_keys())},
          {"derive", key_docs(postproc::derive_keys())}};
}

std::string with_key_tables(const std::string& text) {
  const std::string open = "<!-- keys: ", close = "<!-- end keys -->";
  const std::vector<KeyTableDoc> tables = case_key_tables();
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t a = text.find(open, pos);
    if (a == std::string::npos) break;
    const std::size_t name_end = text.find(" -->", a);
    const std::size_t b = text.find(close, a);
    if (name_end == std::string::npos || b == std::string::npos)
      throw InputError("an unterminated \"" + open + "...\" block at offset " + std::to_string(a));
    const std::string name = text.substr(a + open.size(), name_end - a - open.size());
    std::string table;
    for (const KeyTableDoc& t : tables)
      if (t.section == name) table = key_table_markdown(t.keys);
    if (table.empty()) throw InputError("no case table \"" + name + "\" for the block at offset " + std::to_string(a));
    out += text.substr(pos, name_end + 4 - pos) + "\n" + table + text.substr(b, close.size());
    pos = b + close.size();
  }
  return out + text.substr(pos);
}

Case load_case(const std::filesystem::path& path, const std::filesystem::path& out_override,
               std::FILE* warnings_to) {
  Case c = load_case(CaseFile::load(path), path.stem().string(), out_override);
  const std::vector<SweepMember> members = expand_sweep(c);  // validates every member before anything runs
  // A sweep's members carry every value that runs; the base case's own value of a swept
  // key never does, so its warnings are the members'. Each once, however many members,
  // and named after the case file when the case itself has that value.
  if (!members.empty()) {
    const std::vector<CaseWarning> own = std::move(c.warnings);
    auto same = [](const CaseWarning& a, const CaseWarning& b) {
      return a.key == b.key && a.value == b.value && a.reason == b.reason;
    };
    c.warnings.clear();
    for (const SweepMember& m : members)
      for (const CaseWarning& w : m.c.warnings) {
        if (std::any_of(c.warnings.begin(), c.warnings.end(), [&](const CaseWarning& o) { return same(o, w); }))
          continue;
        const auto in_case = std::find_if(own.begin(), own.end(), [&](const CaseWarning& o) { return same(o, w); });
        c.warnings.push_back(in_case != own.end() ? *in_case : w);
      }
  }
  if (warnings_to)
    for (const CaseWarning& w : c.warnings) std::fprintf(warnings_to, "dynstab: warning: %s\n", w.message().c_str());
  return c;
}

Case load_case(CaseFile file, const std::string& default_name, const std::filesystem::path& out_override) {
  return load_named_case(std::move(file), default_name, out_override, max_case_name_length);
}

namespace {

/// load_case with the name limit of a case (its own name) or of a sweep member (the
/// case's name with the swept values appended, checked by expand_sweep).
Case load_named_case(CaseFile file, const std::string& default_name, const std::filesystem::path& out_override,
                     std::size_t max_name_length) {
  Case c{std::move(file), {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  c.file.check_sections({"case", "geometry", "mesh", "flow", "solver", "motion", "derive", "sweep"});

  Section meta = c.file.section("case");
  CaseTable table;
  read_keys(meta, case_keys(), table);
  c.name = table.name;
  const bool from_stem = c.name.empty();  // absent or "": the file's stem
  if (from_stem) c.name = default_name;
  check_name(meta, c.name, from_stem, max_name_length);
  c.description = table.description;
  if (meta.has("store")) {
    if (table.store.empty()) meta.fail("store", "a folder for the result store (relative to the case file)");
    c.store = std::filesystem::path(c.file.file()).parent_path() / table.store;
  }

  c.geometry = geometry::GeometryConfig::from_section(c.file.section("geometry"));

  c.mesh = mesher::MeshConfig::from_section(c.file.section("mesh"));
  c.mesh.validate(c.file.file(), c.geometry);
  if (c.file.section("flow").present()) c.flow = solver::FlowConfig::from_section(c.file.section("flow"));
  c.solver = solver::SolverConfig::from_section(c.file.section("solver"));
  c.motions = motion::motions_from_section(c.file.section("motion"));
  if (!c.motions.empty() && !c.flow)
    throw InputError(c.file.file() + ": the motions of [motion] need a [flow] table with at least mach = <M>");
  for (const auto& m : c.motions)  // every run's kinematics, checked up front
    for (std::size_t run = 0; run < m.n_runs(); ++run) m.motion(c.flow->mach, run);
  c.derive = postproc::DeriveConfig::from_section(c.file.section("derive"));

  c.out_dir = out_override.empty() ? std::filesystem::path("runs") / c.name : out_override;
  c.warnings = c.file.warnings();
  return c;
}

std::string member_suffix(const SweepAxis& axis, const SweepValue& value) {
  std::string s = axis.path.back() + to_string(value);
  for (char& ch : s)
    if (!name_char(ch)) ch = '_';
  return s;
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}
}  // namespace

std::vector<SweepMember> expand_sweep(const Case& base) {
  bool zip = false;
  if (!base.file.section("sweep").present()) return {};
  const std::vector<SweepAxis> axes = base.file.sweep_axes(zip);  // refuses too many members

  // Index tuples of the members: zip walks the lists together, product takes every
  // combination (the last axis varies fastest).
  std::vector<std::vector<std::size_t>> tuples;
  if (zip) {
    for (std::size_t i = 0; i < axes.front().values.size(); ++i) tuples.emplace_back(axes.size(), i);
  } else {
    tuples.emplace_back();
    for (const auto& axis : axes) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& t : tuples)
        for (std::size_t i = 0; i < axis.values.size(); ++i) {
          next.push_back(t);
          next.back().push_back(i);
        }
      tuples = std::move(next);
    }
  }

  std::vector<SweepMember> members;
  std::unordered_map<std::string, std::string> folder_of;  // lower-case folder name -> member label
  for (const auto& t : tuples) {
    std::vector<std::pair<std::vector<std::string>, SweepValue>> values;
    std::vector<std::pair<std::string, SweepValue>> dotted;
    std::string name = base.name, label;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const SweepValue& v = axes[a].values[t[a]];
      values.emplace_back(axes[a].path, v);
      dotted.emplace_back(axes[a].dotted(), v);
      name += '-';
      name += member_suffix(axes[a], v);
      if (!label.empty()) label += ", ";
      label += axes[a].dotted();
      label += '=';
      label += to_string(v);
    }
    if (name.size() > max_member_name_length)
      throw InputError(base.file.file() + ": case.name: the folder name of sweep member " + label + " is " +
                       std::to_string(name.size()) + " characters long (the case name, then each swept key and value); " +
                       "expected at most " + std::to_string(max_member_name_length) +
                       ": shorten case.name or the swept values");
    // Equal names would share one folder, and so would names equal but for case on a
    // case-insensitive file system (a value listed twice, "A" and "a", "a/b" and "a_b").
    const auto [it, fresh] = folder_of.emplace(lower(name), label);
    if (!fresh)
      throw InputError(base.file.file() + ": sweep members " + it->second + " and " + label +
                       " would share one output folder (" + name +
                       ", equal ignoring case); list each value once, with values that differ in more than case");
    try {
      Case m = load_named_case(base.file.with_values(values, name), name, base.out_dir / name, max_member_name_length);
      members.push_back({std::move(m), label, std::move(dotted)});
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (in sweep member " + label + ")");
    }
  }
  return members;
}

}  // namespace dynstab::app
