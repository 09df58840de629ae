// A whole case file, read and validated up front: every section of every stage is parsed
// before anything is written, so a bad key never leaves a half-updated output folder.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "dynstab/case_file.hpp"
#include "dynstab/geometry.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/motion.hpp"
#include "dynstab/postproc.hpp"
#include "dynstab/solver/config.hpp"

namespace dynstab::app {

/// Case names become folder names (runs/<name>/, the store's <name>/): a name of letters,
/// digits, '_', '-' and '.', not starting with '.' or '-' (no "..", no hidden folder), at
/// most this long. On a case-insensitive file system (macOS, Windows) names that differ
/// only in case share one folder; the members of one sweep are refused when they would.
inline constexpr std::size_t max_case_name_length = 100;
/// A sweep member's folder is the case name with each swept key and value appended
/// ("quickstart-mach1.89-cg_x5.5"); it must stay well under the 255 bytes most file
/// systems allow for a name (the store adds ".partial" to it while writing).
inline constexpr std::size_t max_member_name_length = 200;

struct Case {
  CaseFile file;
  std::string name;                 // [case] name, default: the file's stem
  std::string description;          // [case] description
  std::filesystem::path out_dir;    // runs/<name>/ or --out
  std::filesystem::path store;      // [case] store, relative to the case file's folder ("": none)
  geometry::GeometryConfig geometry;
  postproc::DeriveConfig derive;    // [derive]
  mesher::MeshConfig mesh;          // [mesh]
  std::optional<solver::FlowConfig> flow;  // [flow]; required by the solve stage
  solver::SolverConfig solver;      // [solver]
  std::vector<motion::MotionConfig> motions;  // [motion] or [motion.<name>]; need [flow]
  std::vector<CaseWarning> warnings;  // valid values outside their recommended ranges
};

/// Loads and validates `path` and every member of its sweep; `out_override` (if non-empty)
/// replaces runs/<name>/. Values outside their recommended ranges are printed once each to
/// `warnings_to` ("dynstab: warning: ..."; nullptr: not printed) and kept in
/// Case::warnings (a sweep's are its members').
Case load_case(const std::filesystem::path& path, const std::filesystem::path& out_override,
               std::FILE* warnings_to = stderr);
/// Validates a parsed case; `default_name` (the file's stem) is used when [case] has no
/// name or an empty one. Its warnings are in Case::warnings (nothing is printed).
Case load_case(CaseFile file, const std::string& default_name, const std::filesystem::path& out_override);

/// One member of a sweep: its case (with the swept values set) and a label of the values.
struct SweepMember {
  Case c;
  std::string label;  // "flow.mach=1.89, geometry.cg_x=5.5"
  std::vector<std::pair<std::string, SweepValue>> values;  // ("flow.mach", 1.89), in the sweep's order
};

/// The members of the case's [sweep] (product or zip of the listed values), each loaded
/// and validated in full before anything runs; a case without [sweep] gives no members.
/// Member output folders are <out_dir>/<member name>. Throws InputError naming the member,
/// for a sweep of more than [sweep] max_members members (before expanding it), for a
/// member name longer than max_member_name_length and for two members whose folder names
/// are equal ignoring case.
std::vector<SweepMember> expand_sweep(const Case& base);

/// The documentation of one case-file table's keys, from their declarations.
struct KeyTableDoc {
  std::string section;  // "solver"
  std::vector<KeyDoc> keys;
};
/// Every table of a case file, in the README's order.
std::vector<KeyTableDoc> case_key_tables();
/// `text` (the README) with every block between "<!-- keys: <section> -->" and
/// "<!-- end keys -->" replaced by that table's generated key table. Throws InputError for
/// an unterminated block or an unknown section.
std::string with_key_tables(const std::string& text);

}  // namespace dynstab::app
