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
#include "dynstab/manifest.hpp"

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
  t.parameters = c.derive.canonical() + ";" + sources.canonical() + ";case=" + c.name +
                 ";cg_x=" + std::to_string(c.geometry.cg_x);
  t.outputs = {"derivatives.csv", "derivatives.json"};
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
      in.steady = postproc::read_load_history(sources.steady);
      in.steady_wall_s = wall_of(sources.steady, sources.steady_stage);
    }
    for (const auto& h : sources.harmonic) {
      in.harmonic.push_back({h.name, postproc::read_load_history(h.history), h.motion,
                             wall_of(h.history, sources.motion_stage)});
    }
    for (const auto* list : {&sources.cprm, &sources.crrm}) {
      for (const auto& r : *list) {
        postproc::RateInput ri{r.name, {}, 0.0};
        std::set<std::filesystem::path> folders_seen;  // runs sharing a folder share its manifest
        for (const auto& p : r.histories) {
          ri.runs.push_back(postproc::read_load_history(p));
          if (folders_seen.insert(p.parent_path()).second) ri.wall_s += wall_of(p, sources.motion_stage);
        }  // NaN if any run has no manifest
        (list == &sources.cprm ? in.cprm : in.crrm).push_back(std::move(ri));
      }
    }
    const auto res = postproc::derive(in, config, ctx.task.dir);
    std::printf("derive: %s\n", (ctx.task.dir / "derivatives.csv").c_str());
    std::fputs(postproc::format_derivatives_text(res.rows).c_str(), stdout);
    std::fflush(stdout);
  };
  return t;
}

}  // namespace dynstab::app
