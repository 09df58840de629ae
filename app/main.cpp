// dynstab: geometry -> mesh -> moving-mesh Euler -> dynamic stability derivatives.
// One subcommand per stage; `run` chains them. Library errors are typed exceptions that
// this file alone maps to exit codes (see dynstab/errors.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include "case.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/version.hpp"
#include "mpi_run.hpp"
#include "plan.hpp"
#include "slurm.hpp"
#include "stages.hpp"
#include "stop_request.hpp"

namespace {

struct Args {
  std::string case_path;
  std::string out;
  std::string store;
  std::string members;
  std::vector<std::string> force;
  bool dry_run = false;
  int jobs = 1;
  int threads = 0;
  double max_cpu_hours = 200.0;
  int task = -1;  // --task: this task of the plan alone
  // dynstab slurm:
  int ranks = 1;
  std::string partition, time_limit, account, script_dir;
};

void add_case_options(CLI::App* cmd, Args& a) {
  cmd->add_option("case", a.case_path, "case file (TOML)")->required();
  cmd->add_option("--out", a.out, "output folder (default: runs/<case name>/)");
  cmd->add_option("--store", a.store, "result store: keep each finished member's small results there and take "
                                      "those whose inputs match instead of computing them (default: [case] store)");
  cmd->add_option("--force", a.force, "rerun this stage (and what depends on it) even if up to date; "
                                      "repeatable: geometry, mesh, steady, motion, derive")
      ->expected(0, 1);
  cmd->add_flag("--dry-run", a.dry_run, "print what would run and why, run nothing");
  cmd->add_option("--members", a.members, "run only the sweep members whose name matches this regular expression "
                                          "(the others are taken from their folders or the store, else left out)");
  cmd->add_option("-j,--jobs", a.jobs, "independent tasks to run at once")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", a.threads, "threads in all (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-cpu-hours", a.max_cpu_hours,
                  "refuse to start when the tasks to run may take more CPU hours than this, at their iteration "
                  "limits (default 200)")
      ->check(CLI::PositiveNumber);
}

/// "1.2 GB", "34 MB", "5 kB": an estimate's size for --dry-run.
std::string format_bytes(std::uint64_t bytes) {
  char buf[32];
  const double b = static_cast<double>(bytes);
  if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.1f GB", b / 1e9);
  else if (b >= 1e6) std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  else std::snprintf(buf, sizeof buf, "%.0f kB", b / 1e3);
  return buf;
}

/// "0.4 h", "12 min", "35 s".
std::string format_hours(double seconds) {
  char buf[32];
  if (seconds >= 3600) std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  else if (seconds >= 60) std::snprintf(buf, sizeof buf, "%.0f min", seconds / 60);
  else std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  return buf;
}

/// The CPU seconds the tasks that will run take at their iteration limits, and how many
/// of them have no bound before they start (explicit runs from a Courant number).
struct CpuBound {
  double seconds = 0.0;
  int unknown = 0;
};
CpuBound cpu_bound(const dynstab::app::Pipeline& p, const std::vector<dynstab::app::TaskDecision>& plan) {
  CpuBound b;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (!plan[i].run) continue;
    b.seconds += p.tasks()[i].cpu_s_bound;
    b.unknown += p.tasks()[i].cpu_s_bound <= 0 && !p.tasks()[i].work.empty();
  }
  return b;
}

/// The word --dry-run prints for a decision.
const char* action_word(const dynstab::app::TaskDecision& d) {
  using dynstab::app::TaskSource;
  switch (d.source) {
    case TaskSource::run: return "run";
    case TaskSource::up_to_date: return "skip";
    case TaskSource::linked: return "link";
    case TaskSource::stored: return "store";
    case TaskSource::not_needed: return "-";
    case TaskSource::deferred: return "later";
  }
  return "?";
}

/// The stages --force names; a bare --force is the one the subcommand names.
std::set<std::string> forced_stages(const Args& a, const std::string& stage_of_bare_force) {
  std::set<std::string> force(a.force.begin(), a.force.end());
  if (force.erase("")) force.insert(stage_of_bare_force);
  return force;
}

/// Runs `p` (or prints its plan); returns the exit code.
int run_pipeline(dynstab::app::Pipeline p, const dynstab::app::Case& c, const Args& a,
                 const std::string& stage_of_bare_force, int threads) {
  // Tasks of every case under runs/ are shared through one index; a case written with
  // --out elsewhere keeps to itself.
  if (a.out.empty()) p.set_task_index(c.out_dir.parent_path() / ".task_index");
  if (a.task >= 0) {  // this task alone: every other one is only read if it is done
    if (a.task >= static_cast<int>(p.tasks().size()))
      throw dynstab::InputError("--task " + std::to_string(a.task) + ": the plan has tasks 0.." +
                                std::to_string(p.tasks().size() - 1));
    for (int i = 0; i < static_cast<int>(p.tasks().size()); ++i)
      if (i != a.task) p.task(i).deferred = true;
    p.task(a.task).wanted = true;
  }
  p.set_result_store(a.store.empty() ? c.store : std::filesystem::path(a.store));
  const std::set<std::string> force = forced_stages(a, stage_of_bare_force);
  if (a.dry_run) {
    const auto plan = p.plan(force);
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      // What a task that runs (or is linked or stored) writes; nothing for the others.
      const bool writes = plan[i].source != dynstab::app::TaskSource::up_to_date &&
                          plan[i].source != dynstab::app::TaskSource::not_needed &&
                          plan[i].source != dynstab::app::TaskSource::deferred;
      const std::uint64_t bytes = writes ? p.tasks()[i].output_bytes_estimate : 0;
      total += bytes;
      std::printf("%-5s %-28s %9s  %s\n", action_word(plan[i]), p.tasks()[i].label.c_str(),
                  bytes ? format_bytes(bytes).c_str() : "", plan[i].reason.c_str());
      if (plan[i].run && !p.tasks()[i].work.empty())
        std::printf("      %s%s\n", p.tasks()[i].work.c_str(),
                    p.tasks()[i].cpu_s_bound > 0 ? (": <= " + format_hours(p.tasks()[i].cpu_s_bound) + " CPU").c_str() : "");
    }
    const CpuBound cpu = cpu_bound(p, plan);
    std::printf("writes about %s in all; runs at most %s CPU%s\n", format_bytes(total).c_str(),
                format_hours(cpu.seconds).c_str(),
                cpu.unknown ? (" (and " + std::to_string(cpu.unknown) + " explicit runs not known before they start)").c_str() : "");
    return 0;
  }
  const CpuBound cpu = cpu_bound(p, p.plan(force));
  if (cpu.seconds > a.max_cpu_hours * 3600.0)
    throw dynstab::InputError("the tasks to run may take up to " + format_hours(cpu.seconds) +
                              " CPU at their iteration limits, more than --max-cpu-hours " +
                              dynstab::format_number(a.max_cpu_hours) +
                              " (--dry-run lists them; raise the limit, or run a part with --members)");
  const auto r = p.execute(a.jobs, threads, force, std::cout, dynstab::app::stop_requested);
  std::printf("%d ran, %d up to date, %d failed, %d not run", r.ran, r.skipped, r.failed, r.not_run);
  if (r.linked + r.stored > 0) std::printf(" (of those up to date: %d linked, %d from the store)", r.linked, r.stored);
  if (r.deferred > 0) std::printf(", %d left for later (--members)", r.deferred);
  std::printf("\n");
  for (const auto& f : r.failures) std::fprintf(stderr, "dynstab: error: %s\n", f.c_str());
  if (dynstab::app::stop_requested()) {  // 128 + the signal, as a shell reports a signal's stop
    std::fprintf(stderr, "dynstab: stopped by signal %d; the same command continues\n", dynstab::app::stop_signal());
    return 128 + dynstab::app::stop_signal();
  }
  return r.ok() ? 0 : 1;
}

/// Threads of this process: --threads, else its share of the node's cores (an MPI run's
/// processes on one node split them: hybrid MPI and OpenMP).
int threads_of_process(const Args& a, const dynstab::app::MpiRun* mpi) {
  if (a.threads > 0) return a.threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / (mpi ? mpi->processes_on_node() : 1));
}

/// A pipeline command, alone or as one process of an MPI run (mpi_run.hpp); the exit code.
int run_command(dynstab::app::Pipeline p, const dynstab::app::Case& c, const Args& a,
                const std::string& stage_of_bare_force, dynstab::app::MpiRun* mpi) {
  const int threads = threads_of_process(a, mpi);
  if (!mpi || mpi->size() == 1) return run_pipeline(std::move(p), c, a, stage_of_bare_force, threads);
  if (mpi->rank() != 0) {
    if (!a.dry_run) mpi->follow(p, threads);
    return 0;
  }
  mpi->lead(p);
  struct Finish {  // the others stop following however rank 0 leaves the pipeline
    dynstab::app::MpiRun* mpi;
    bool dry_run;
    ~Finish() {
      if (!dry_run) mpi->finish();
    }
  } finish{mpi, a.dry_run};
  std::printf("MPI run: %d processes in %d group%s (each solve task on one group), %d threads each\n", mpi->size(),
              mpi->groups(), mpi->groups() > 1 ? "s" : "", threads);
  return run_pipeline(std::move(p), c, a, stage_of_bare_force, threads);
}

/// `dynstab slurm`: the scripts of the plan's tasks that would run; returns the exit code.
int write_slurm(const dynstab::app::Case& c, const Args& a) {
  namespace fs = std::filesystem;
  if (!c.flow) throw dynstab::InputError(a.case_path + ": dynstab slurm needs a [flow] table");
  dynstab::app::Pipeline p = dynstab::app::plan_case(c, dynstab::app::StageName::derive, a.members);
  // Each element plans the case again and runs its task when it is not up to date: a task
  // forced here would be forced again in every element after it, whose upstream then
  // never counts as done.
  if (!a.force.empty())
    throw dynstab::InputError("dynstab slurm: --force is not supported; rerun the stage with `dynstab run --force` "
                              "first, or delete its folder, then write the scripts");
  p.set_result_store(a.store.empty() ? c.store : fs::path(a.store));
  const auto plan = p.plan({});
  dynstab::app::SlurmOptions o;
  o.threads = a.threads > 0 ? a.threads : 1;
  o.ranks = a.ranks;
  o.partition = a.partition;
  o.time_limit = a.time_limit;
  o.account = a.account;
  o.dynstab = fs::canonical("/proc/self/exe");
  o.run_arguments = {fs::absolute(a.case_path).string(), "--out", fs::absolute(c.out_dir).string()};
  if (!a.store.empty()) o.run_arguments.insert(o.run_arguments.end(), {"--store", fs::absolute(a.store).string()});
  const fs::path dir = a.script_dir.empty() ? c.out_dir / "slurm" : fs::path(a.script_dir);
  const auto waves = dynstab::app::write_slurm_scripts(p, plan, "dynstab-" + c.name, o, dir);
  if (waves.empty()) {
    std::printf("nothing to run: every task of %s is up to date; no script written\n", a.case_path.c_str());
    return 0;
  }
  std::size_t n = 0;
  for (const auto& w : waves) n += w.size();
  std::printf("%zu tasks in %zu waves: %s/wave0.sbatch .. wave%zu.sbatch; submit them with\n  %s/submit.sh\n", n,
              waves.size(), dir.c_str(), waves.size() - 1, dir.c_str());
  return 0;
}

/// `dynstab keys`: the key tables, printed or written into a Markdown file.
int print_keys(const std::string& section, const std::string& update) {
  if (!update.empty()) {
    std::ifstream in(update, std::ios::binary);
    if (!in) throw dynstab::InputError("cannot read " + update);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string updated = dynstab::app::with_key_tables(text);
    if (updated == text) {
      std::printf("%s: the key tables are up to date\n", update.c_str());
    } else {
      dynstab::write_file_atomic(update, updated);
      std::printf("%s: key tables rewritten\n", update.c_str());
    }
    return 0;
  }
  bool found = false;
  for (const auto& t : dynstab::app::case_key_tables()) {
    if (!section.empty() && t.section != section) continue;
    std::printf("### [%s]\n\n%s\n", t.section.c_str(), dynstab::key_table_markdown(t.keys).c_str());
    found = true;
  }
  if (!found) throw dynstab::InputError("no case table \"" + section + "\" (case, geometry, mesh, flow, solver, motion, derive)");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dynstab;
  CLI::App cli{"dynstab: dynamic stability derivatives of finned projectiles by prescribed-motion Euler CFD"};
  cli.set_version_flag("--version", std::string(version()));
  cli.require_subcommand(1);
  Args a;
  auto* geometry = cli.add_subcommand("geometry", "build the parametric geometry (STEP, STL, geometry.json)");
  auto* mesh = cli.add_subcommand("mesh", "generate the CH-topology hex mesh (mesh.cgns)");
  auto* solve = cli.add_subcommand("solve", "solve the Euler equations (steady start and motions)");
  auto* derive = cli.add_subcommand("derive", "derive the stability derivatives from the load histories");
  auto* run = cli.add_subcommand("run", "run the whole chain, skipping stages that are up to date");
  auto* slurm = cli.add_subcommand("slurm", "write batch scripts that run the chain on a Slurm cluster: one job "
                                            "array per wave of independent tasks, each after the last");
  for (auto* cmd : {geometry, mesh, solve, derive, run, slurm}) add_case_options(cmd, a);
  run->add_option("--task", a.task, "run this task of the plan alone (its index; what it reads must be done): "
                                    "the job-array element of `dynstab slurm`")
      ->check(CLI::NonNegativeNumber);
  slurm->add_option("--ranks", a.ranks, "MPI processes per solve task (srun --ntasks, through PMIx: each task an "
                                        "MPI run of dynstab)")
      ->check(CLI::PositiveNumber);
  slurm->add_option("--partition", a.partition, "Slurm partition (default: the cluster's)");
  slurm->add_option("--time", a.time_limit, "time limit of each array element, HH:MM:SS (default: the partition's)");
  slurm->add_option("--account", a.account, "Slurm account");
  slurm->add_option("--script-dir", a.script_dir, "where the scripts go (default: <output folder>/slurm)");
  auto* keys = cli.add_subcommand("keys", "print the case-file keys (the README's tables), or rewrite them in a file");
  std::string keys_section, keys_update;
  keys->add_option("section", keys_section, "one table: case, geometry, mesh, flow, solver, motion, derive");
  keys->add_option("--update", keys_update,
                   "rewrite the key tables of this Markdown file (between \"<!-- keys: <section> -->\" and "
                   "\"<!-- end keys -->\") from the declarations");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }

  app::install_stop_handlers();
  // Under mpirun (or srun) with several processes: every one runs this command, rank 0
  // leads (mpi_run.hpp). Without a launcher MPI is never started.
  std::unique_ptr<app::MpiRun> mpi_run;
  try {
    // -j J: J groups of processes, each running one solve task at a time.
    if (app::launched_by_mpi()) mpi_run = std::make_unique<app::MpiRun>(&argc, &argv, a.jobs);
  } catch (const Error& e) {
    std::fprintf(stderr, "dynstab: error: %s\n", e.what());
    return e.exit_code();
  }
  app::MpiRun* const mpi = mpi_run.get();
  if (mpi && mpi->rank() != 0 && (keys->parsed() || slurm->parsed())) return 0;  // rank 0 writes them
  // Rank 0 prints the pipeline; a group's rank 0 the progress of the tasks its group runs.
  if (mpi && !mpi->leads_group() && std::freopen("/dev/null", "w", stdout) == nullptr) return 1;
  try {
    if (keys->parsed()) return print_keys(keys_section, keys_update);
    const app::Case c = app::load_case(a.case_path, a.out, mpi && mpi->rank() != 0 ? nullptr : stderr);  // once
    if (slurm->parsed()) return write_slurm(c, a);
    if (geometry->parsed()) {
      return run_command(app::plan_case(c, app::StageName::geometry, a.members), c, a, "geometry", mpi);
    } else if (mesh->parsed()) {
      return run_command(app::plan_case(c, app::StageName::mesh, a.members), c, a, "mesh", mpi);
    } else if (solve->parsed()) {
      return run_command(app::plan_case(c, app::StageName::motion, a.members), c, a, "steady", mpi);
    } else if (derive->parsed() || run->parsed()) {
      // The whole chain; without a [flow] table there is nothing to solve, so it ends
      // after the mesh.
      if (!c.flow) {
        if (derive->parsed()) throw InputError(a.case_path + ": dynstab derive needs a [flow] table");
        std::printf("%s has no [flow] table: the chain ends after the mesh stage\n", a.case_path.c_str());
        return run_command(app::plan_case(c, app::StageName::mesh, a.members), c, a, "mesh", mpi);
      }
      return run_command(app::plan_case(c, app::StageName::derive, a.members), c, a,
                         derive->parsed() ? "derive" : "geometry", mpi);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "dynstab: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynstab: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
