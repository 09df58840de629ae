#include "plan.hpp"

#include <map>
#include <tuple>

#include "dynstab/load_history.hpp"
#include "stage_derive.hpp"
#include "stage_motion.hpp"
#include "stages.hpp"

namespace dynstab::app {

namespace {

/// Adds `t` unless an equal task (same stage, parameters and upstream) is there already.
class SharedTasks {
 public:
  explicit SharedTasks(Pipeline& p) : p_(p) {}
  /// Output folder of task i (a shared task's folder is its first member's).
  const std::filesystem::path& dir(int i) const { return p_.tasks()[static_cast<std::size_t>(i)].dir; }
  int add(Task t) {
    auto key = std::make_tuple(t.stage, t.parameters, t.deps);
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int i = p_.add(std::move(t));
    index_.emplace(std::move(key), i);
    return i;
  }

 private:
  Pipeline& p_;
  std::map<std::tuple<std::string, std::string, std::vector<int>>, int> index_;
};

/// Names a sweep member's task after the member that first needs it.
Task labelled(Task t, const std::string& member) {
  if (!member.empty()) t.label += " [" + member + "]";
  return t;
}

void add_member(SharedTasks& tasks, const Case& c, const std::string& member, StageName last) {
  const StageFolders folders = StageFolders::single(c.out_dir);
  const int geometry = tasks.add(labelled(geometry_task(c, folders), member));
  if (last == StageName::geometry) return;
  StageFolders mesh_folders = folders;
  mesh_folders.geometry = tasks.dir(geometry);
  Task mesh = mesh_task(c, mesh_folders);
  mesh.deps = {geometry};
  const int mesh_index = tasks.add(labelled(std::move(mesh), member));
  if (last == StageName::mesh) return;
  StageFolders steady_folders = folders;
  steady_folders.mesh = tasks.dir(mesh_index);
  Task steady = steady_task(c, steady_folders);
  steady.deps = {mesh_index};
  const int steady_index = tasks.add(labelled(std::move(steady), member));
  if (last == StageName::steady) return;

  // What the derive task reads: the static history and every motion run's history.
  DeriveSources sources;
  sources.mach = c.flow->mach;
  sources.alpha_deg = c.flow->alpha_deg;
  sources.mesh_level = c.mesh.level;
  sources.mesh_quality = tasks.dir(mesh_index) / mesh::quality_file;
  sources.n_fins = c.geometry.fin_count;
  sources.steady = tasks.dir(steady_index) / loads::history_file;
  std::vector<int> derive_deps{steady_index};
  // Each motion run starts from the steady solution at its initial attitude: the [flow]
  // steady task when that is the same attitude, else one of its own (stage_motion.hpp).
  for (const auto& m : c.motions)
    for (std::size_t run = 0; run < m.n_runs(); ++run) {
      StageFolders start_folders = steady_folders;
      start_folders.steady = steady_folder_for(c, folders, m, run);
      Task start = steady_task(steady_case_for(c, m, run), start_folders);
      start.deps = {mesh_index};
      const int start_index = tasks.add(labelled(std::move(start), member));
      Task motion = motion_task(c, steady_folders, m, run, tasks.dir(start_index));
      motion.deps = {mesh_index, start_index};
      const int motion_index = tasks.add(labelled(std::move(motion), member));
      derive_deps.push_back(motion_index);
      const std::filesystem::path history = tasks.dir(motion_index) / loads::history_file;
      if (const auto* h = std::get_if<motion::HarmonicPitchConfig>(&m.params)) {
        sources.harmonic.push_back(
            {m.run_name(run), history, {h->alpha0_deg, h->amplitude_deg, h->reduced_frequency, c.flow->mach, 0.0}});
      } else {
        auto& list = m.type() == motion::MotionType::constant_pitch_rate ? sources.cprm : sources.crrm;
        if (run == 0) list.push_back({m.name, {}});
        list.back().histories.push_back(history);
      }
    }
  if (last == StageName::motion) return;
  Task derive = derive_task(c, folders, sources);
  derive.deps = derive_deps;
  tasks.add(labelled(std::move(derive), member));
}

}  // namespace

Pipeline plan_case(const Case& c, StageName last) {
  Pipeline p;
  SharedTasks tasks(p);
  const std::vector<SweepMember> members = expand_sweep(c);
  if (members.empty()) {
    add_member(tasks, c, "", last);
  } else {
    for (const auto& m : members) add_member(tasks, m.c, m.c.name, last);
  }
  return p;
}

}  // namespace dynstab::app
