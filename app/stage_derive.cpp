// Derive stage task (see stage_derive.hpp).
#include "stage_derive.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/manifest.hpp"
#include "dynstab/sweep_summary.hpp"
#include "dynstab/version.hpp"
#include <nlohmann/json.hpp>

namespace dynstab::app {
namespace {

/// Wall time recorded in the manifest of the stage that wrote `history` (NaN if none).
double wall_of(const std::filesystem::path& history, const std::string& stage) {
  Manifest m;
  if (read_manifest(history.parent_path(), stage, m)) return m.wall_s;
  return std::numeric_limits<double>::quiet_NaN();
}

/// "n_cells" of a mesh_quality.json (-1 when the file or the key is missing: the column
/// is then left empty rather than failing the derivation).
std::int64_t cells_of(const std::filesystem::path& quality) {
  std::string text;
  try {
    text = read_file(quality);
  } catch (const IoError&) {
    return -1;
  }
  const auto k = text.find("\"n_cells\":");
  if (k == std::string::npos) return -1;
  return std::strtoll(text.c_str() + k + 10, nullptr, 10);
}

/// cost.json: what each task the derivation rests on cost (from its manifest).
void write_cost(const std::filesystem::path& path, const std::vector<std::pair<std::filesystem::path, std::string>>& upstream) {
  nlohmann::ordered_json j;
  double wall = 0.0, core = 0.0;
  auto& tasks = j["tasks"] = nlohmann::ordered_json::array();
  for (const auto& [dir, stage] : upstream) {
    Manifest m;
    if (!read_manifest(dir, stage, m)) continue;
    const int threads = std::max(1, m.threads);
    tasks.push_back({{"stage", stage}, {"folder", dir.filename().string()}, {"wall_s", m.wall_s}, {"threads", threads},
                     {"made_by", made_by(m.version, m.commit)}});
    wall += m.wall_s;
    core += m.wall_s * threads;
  }
  j["wall_s"] = wall;
  j["core_s"] = core;
  j["made_by"] = made_by(version(), commit());
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace

std::string DeriveSources::canonical() const {
  std::ostringstream os;
  os.precision(17);
  os << "mach=" << mach << ";alpha_deg=" << alpha_deg << ";mesh_level=" << mesh_level << ";cells=" << cells
     << ";n_fins=" << n_fins << ";steady=" << steady.filename().string();
  for (const auto& h : harmonic) {
    os << ";harmonic:" << h.name << ":" << h.history.filename().string() << ":" << h.motion.alpha0_deg << ","
       << h.motion.amplitude_deg << "," << h.motion.reduced_frequency << "," << h.motion.mach << "," << h.motion.t0;
  }
  if (!transfer_harmonic.empty()) {
    os << ";transfer_from_cg=" << transfer_from_cg << ";steady_about_it=" << steady_about_transfer_cg;
    for (const auto& h : transfer_harmonic)
      os << ";transfer:" << h.name << ":" << h.history.parent_path().filename().string() << ":" << h.motion.alpha0_deg
         << "," << h.motion.amplitude_deg << "," << h.motion.reduced_frequency << "," << h.motion.mach;
  }
  for (const auto* list : {&cprm, &crrm}) {
    os << (list == &cprm ? ";cprm" : ";crrm");
    for (const auto& r : *list) {
      os << ":" << r.name;
      for (const auto& p : r.histories) os << "," << p.filename().string();
    }
  }
  return os.str();
}

Task derive_task(const Case& c, const StageFolders& folders, const DeriveSources& sources) {
  Task t;
  t.label = "derive";
  t.stage = "derive";
  t.dir = folders.derive;
  t.parameters = c.derive.canonical() + ";" + sources.canonical() + ";case=" + c.name + ";" + cg_parameter(c);
  t.outputs = {"derivatives.csv", "derivatives.json", cost_file};
  // The result store keeps the table, its cost and the load histories it came from.
  t.store_key = c.name;
  if (!sources.steady.empty()) t.store_extras.push_back({sources.steady, "steady_" + sources.steady.filename().string()});
  for (const auto& h : sources.harmonic) t.store_extras.push_back({h.history, h.name + "_" + h.history.filename().string()});
  for (const auto& h : sources.transfer_harmonic)
    t.store_extras.push_back({h.history, h.name + "_about_cg_" + format_number(sources.transfer_from_cg) + "_" +
                                             h.history.filename().string()});
  for (const auto* list : {&sources.cprm, &sources.crrm})
    for (const auto& r : *list)
      for (const auto& p : r.histories)
        t.store_extras.push_back({p, p.parent_path().filename().string() + "_" + p.filename().string()});
  const postproc::DeriveConfig config = c.derive;
  const std::string name = c.name;
  const double cg = c.geometry.cg_x;
  t.action = [config, name, cg, sources](const TaskContext& ctx) {
    postproc::DeriveInputs in;
    const std::int64_t cells = sources.cells >= 0 || sources.mesh_quality.empty() ? sources.cells
                                                                                   : cells_of(sources.mesh_quality);
    in.run = {name, sources.mach, sources.alpha_deg, cg, sources.mesh_level, cells};
    in.n_fins = sources.n_fins;
    if (!sources.steady.empty()) {
      in.steady = io::read_load_history(sources.steady);
      in.steady_wall_s = wall_of(sources.steady, sources.steady_stage);
      in.steady_converged = read_convergence(sources.steady.parent_path());
    }
    for (const auto& h : sources.harmonic) {
      in.harmonic.push_back({h.name, io::read_load_history(h.history), h.motion,
                             wall_of(h.history, sources.motion_stage), read_convergence(h.history.parent_path())});
    }
    for (const auto& h : sources.transfer_harmonic) {
      in.transfer_harmonic.push_back({h.name, io::read_load_history(h.history), h.motion,
                                      wall_of(h.history, sources.motion_stage), read_convergence(h.history.parent_path())});
    }
    in.transfer_from_cg = sources.transfer_from_cg;
    in.steady_about_transfer_cg = sources.steady_about_transfer_cg;
    for (const auto* list : {&sources.cprm, &sources.crrm}) {
      for (const auto& r : *list) {
        postproc::RateInput ri{r.name, {}, 0.0, true};
        std::set<std::filesystem::path> folders_seen;  // runs sharing a folder share its manifest
        for (const auto& p : r.histories) {
          ri.runs.push_back(io::read_load_history(p));
          ri.converged = ri.converged && read_convergence(p.parent_path());
          if (folders_seen.insert(p.parent_path()).second) ri.wall_s += wall_of(p, sources.motion_stage);
        }  // NaN if any run has no manifest
        (list == &sources.cprm ? in.cprm : in.crrm).push_back(std::move(ri));
      }
    }
    const auto res = postproc::derive(in, config, ctx.task.dir);
    write_cost(ctx.task.dir / cost_file, sources.upstream);
    if (ctx.also_wrote)
      for (const auto& f : res.files) ctx.also_wrote->push_back(f.lexically_relative(ctx.task.dir).string());
    std::fprintf(ctx.out, "derive: %s\n", (ctx.task.dir / "derivatives.csv").c_str());
    std::fputs(postproc::format_derivatives_text(res.rows).c_str(), ctx.out);
    std::fflush(ctx.out);
  };
  return t;
}

namespace {

double number_at(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Task summary_task(const Case& c, const std::filesystem::path& dir, const std::vector<SummarySource>& members) {
  Task t;
  t.label = "summary (" + std::to_string(members.size()) + " members)";
  t.stage = "summary";
  t.dir = dir;
  t.after_failures = true;
  t.outputs = {"summary.csv", "summary.json", "summary.md"};
  // The members, their values and the reference data (compiled in): what the files say.
  std::ostringstream os;
  os.precision(17);
  os << "case=" << c.name;
  for (const auto& m : members) {
    os << ";member=" << m.name << ":" << m.derive_dir.filename().string();
    for (const auto& [key, value] : m.values) os << "," << key << "=" << to_string(value);
  }
  std::string refs;
  for (const auto& r : postproc::builtin_references()) refs += r.source + r.table_fig + std::to_string(r.value) + "\n";
  os << ";references=" << sha256_hex(refs) << ";plots=" << c.derive.plots;
  t.parameters = os.str();
  const std::string name = c.name;
  const bool plots = c.derive.plots;
  t.action = [name, members, plots](const TaskContext& ctx) {
    postproc::SweepSummary s;
    s.case_name = name;
    if (!members.empty())
      for (const auto& [key, value] : members.front().values) s.keys.push_back(key);
    for (std::size_t k = 0; k < members.size(); ++k) {
      const SummarySource& src = members[k];
      postproc::SummaryMember m;
      m.name = src.name;
      for (const auto& [key, value] : src.values) {
        postproc::SweptValue v{key, to_string(value)};
        if (const auto* d = std::get_if<double>(&value)) v.number = *d;
        if (const auto* i = std::get_if<std::int64_t>(&value)) v.number = static_cast<double>(*i);
        m.values.push_back(std::move(v));
      }
      // Only a derivation that finished for these inputs counts: an older table in the
      // folder (from other inputs) is not this member's result.
      Manifest manifest;
      const bool current = k < ctx.upstream_done.size() && ctx.upstream_done[k] &&
                           read_manifest(src.derive_dir, "derive", manifest) &&
                           manifest.inputs_hash == ctx.upstream_hashes[k];
      if (!current) {
        m.status = "failed or not run";
      } else {
        const auto table = src.derive_dir / "derivatives.csv";
        m.rows = postproc::parse_derivatives_csv(read_file(table), table.string());
        try {
          const auto cost = nlohmann::json::parse(read_file(src.derive_dir / cost_file));
          m.wall_s = number_at(cost, "wall_s");
          m.core_s = number_at(cost, "core_s");
          m.made_by = cost.value("made_by", std::string());
        } catch (const std::exception&) {
          m.made_by = made_by(manifest.version, manifest.commit);
        }
      }
      s.members.push_back(std::move(m));
    }
    const bool png = plots && postproc::gnuplot_available();
    const auto files = postproc::write_sweep_summary(ctx.task.dir, s, postproc::builtin_references(), png);
    if (ctx.also_wrote)
      for (const auto& f : files) ctx.also_wrote->push_back(f.lexically_relative(ctx.task.dir).string());
    std::fprintf(ctx.out, "summary: %s (%zu members, %zu files)\n", (ctx.task.dir / "summary.csv").c_str(), members.size(),
                files.size());
    std::fflush(ctx.out);
  };
  return t;
}

}  // namespace dynstab::app
