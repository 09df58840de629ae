#include "pipeline.hpp"
#include "task_log.hpp"

#include <algorithm>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/manifest.hpp"
#include "dynstab/version.hpp"

namespace dynstab::app {
namespace fs = std::filesystem;

int Pipeline::add(Task task) {
  const int index = static_cast<int>(tasks_.size());
  for (int d : task.deps)
    if (d < 0 || d >= index) throw Error("pipeline: task " + task.label + " depends on a later task");
  tasks_.push_back(std::move(task));
  return index;
}

namespace {

/// "dynstab 0.1.0 (abc123), 2026-12-21T12:00:00Z": who made a manifest, and when.
std::string provenance(const Manifest& m) {
  return made_by(m.version, m.commit) + ", " + m.finished_utc;
}

/// Copies `from` to `to` (parents created), replacing `to`; a hard link when `link`
/// and the file system allows it (a linked file is never written again: outputs are
/// replaced by rename, so the link keeps the content its manifest describes).
void place_file(const fs::path& from, const fs::path& to, bool link) {
  fs::create_directories(to.parent_path());
  std::error_code ec;
  fs::remove(to, ec);
  if (link) {
    fs::create_hard_link(from, to, ec);
    if (!ec) return;
  }
  write_file_atomic(to, read_file(from));
}

constexpr std::uintmax_t max_stored_extra_bytes = 512u << 10;  // a load history kept in the store

}  // namespace

fs::path Pipeline::indexed(const Task& t, const std::string& hash) const {
  if (index_dir_.empty()) return {};
  const fs::path entry = index_dir_ / hash;
  std::error_code ec;
  if (!fs::exists(entry, ec)) return {};
  std::string dir;
  try {
    dir = read_file(entry);
  } catch (const IoError&) {
    return {};
  }
  while (!dir.empty() && (dir.back() == '\n' || dir.back() == '\r')) dir.pop_back();
  if (dir.empty() || fs::weakly_canonical(dir, ec) == fs::weakly_canonical(t.dir, ec)) return {};
  return stage_up_to_date(dir, t.stage, hash) ? fs::path(dir) : fs::path();
}

fs::path Pipeline::in_store(const Task& t, const std::string& hash) const {
  if (store_dir_.empty() || t.store_key.empty()) return {};
  const fs::path dir = store_dir_ / t.store_key;
  return stage_up_to_date(dir, t.stage, hash) ? dir : fs::path();
}

std::vector<TaskDecision> Pipeline::plan(const std::set<std::string>& force) const {
  const std::size_t n = tasks_.size();
  std::vector<TaskDecision> out(n);
  std::vector<bool> forced(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const Task& t = tasks_[i];
    std::string chain = "dynstab " + std::string(version()) + "\nstage " + t.stage + "\nparameters " +
                        t.parameters + "\n";
    std::string upstream_reruns, upstream_forced;
    for (int d : t.deps) {
      chain += "upstream " + out[d].inputs_hash + "\n";
      if (out[d].run && upstream_reruns.empty()) upstream_reruns = tasks_[d].label;
      if (forced[d] && upstream_forced.empty()) upstream_forced = tasks_[d].label;
    }
    TaskDecision& dec = out[i];
    dec.inputs_hash = sha256_hex(chain);
    const std::string hash = dec.inputs_hash;
    forced[i] = force.count(t.stage) > 0 || !upstream_forced.empty();
    Manifest m;
    bool stale = false;  // not forced, nothing upstream reruns: only this folder is out of date
    if (force.count(t.stage)) {
      dec = {true, "forced (--force " + t.stage + ")", hash};
    } else if (!upstream_forced.empty()) {
      dec = {true, "upstream " + upstream_forced + " reruns", hash};
    } else if (const fs::path stored = in_store(t, hash); !stored.empty()) {
      read_manifest(stored, t.stage, m);
      dec = {false, "from the store " + stored.string() + " (" + provenance(m) + ")", hash, TaskSource::stored, stored};
    } else if (!upstream_reruns.empty()) {
      dec = {true, "upstream " + upstream_reruns + " reruns", hash};
    } else if (!read_manifest(t.dir, t.stage, m)) {
      dec = {true, "no manifest in " + t.dir.string(), hash};
      stale = true;
    } else if (m.inputs_hash != hash) {
      dec = {true, "parameters or inputs changed", hash};
      stale = true;
    } else {
      dec = {false, "up to date", hash, TaskSource::up_to_date, {}};
      for (const auto& o : t.outputs)
        if (!fs::exists(t.dir / o)) {
          dec = {true, "output " + o + " missing", hash};
          stale = true;
          break;
        }
    }
    if (stale) {
      if (const fs::path other = indexed(t, hash); !other.empty())
        dec = {false, "same inputs as " + other.string() + ": linked", hash, TaskSource::linked, other};
    }
    if (t.deferred && (dec.run || dec.source == TaskSource::linked))
      dec = {false, "not asked for (--members)", hash, TaskSource::deferred, {}};
  }

  // What nothing that runs needs is not run: the tasks a dependency-free task (what the
  // command asked for) or a running task reads from, and so on upstream.
  std::vector<bool> needed(n, true);
  for (const auto& t : tasks_)
    for (int d : t.deps) needed[static_cast<std::size_t>(d)] = false;
  for (std::size_t i = 0; i < n; ++i)
    if (tasks_[i].wanted) needed[i] = true;  // asked for by name (--task)
  for (std::size_t j = n; j-- > 0;) {
    if (!needed[j] || out[j].source != TaskSource::run) continue;
    for (int d : tasks_[j].deps) needed[static_cast<std::size_t>(d)] = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (needed[i] || (out[i].source != TaskSource::run && out[i].source != TaskSource::linked)) continue;
    out[i] = {false, "not needed (what reads it is up to date or stored)", out[i].inputs_hash, TaskSource::not_needed,
              {}};
  }
  return out;
}

void Pipeline::take(const Task& t, const TaskDecision& d) const {
  Manifest m;
  if (!read_manifest(d.from, t.stage, m)) throw IoError(d.from.string() + ": no " + t.stage + " manifest");
  for (const auto& o : m.outputs) place_file(d.from / o, t.dir / o, d.source == TaskSource::linked);
  write_manifest(t.dir, m);
}

void Pipeline::record_index_only(const Task& t, const Manifest& m) const {
  if (index_dir_.empty()) return;
  fs::create_directories(index_dir_);
  write_file_atomic(index_dir_ / m.inputs_hash, fs::absolute(t.dir).lexically_normal().string() + "\n");
}

void Pipeline::record(const Task& t, const Manifest& m) const {
  record_index_only(t, m);
  if (store_dir_.empty() || t.store_key.empty()) return;
  // The small results only (tables, JSON), and small load histories; written beside the
  // old entry and renamed over it, so a stopped run never leaves half an entry.
  const fs::path dest = store_dir_ / t.store_key;
  const fs::path temp = dest.parent_path() / (dest.filename().string() + ".partial");
  fs::remove_all(temp);
  fs::create_directories(temp);
  Manifest kept = m;
  kept.outputs.clear();
  for (const auto& o : m.outputs) {
    const std::string ext = fs::path(o).extension().string();
    if (ext != ".csv" && ext != ".json") continue;
    place_file(t.dir / o, temp / o, false);
    kept.outputs.push_back(o);
  }
  for (const auto& [file, name] : t.store_extras) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec || size > max_stored_extra_bytes) continue;
    place_file(file, temp / "loads" / name, false);
  }
  write_manifest(temp, kept);
  fs::remove_all(dest);
  fs::rename(temp, dest);
}

PipelineResult Pipeline::execute(int jobs, int threads, const std::set<std::string>& force, std::ostream& log,
                                 const std::function<bool()>& stop) const {
  const std::vector<TaskDecision> decisions = plan(force);
  enum class State { waiting, running, done, failed, blocked };
  const std::size_t n = tasks_.size();
  std::vector<State> state(n, State::waiting);
  PipelineResult result;
  std::mutex mu;
  std::condition_variable cv;
  std::mutex exclusive_mu;
  jobs = std::max(1, jobs);
  const int threads_per_task = std::max(1, threads / jobs);
  int running = 0, n_to_run = 0, started = 0;
  for (const auto& d : decisions) n_to_run += d.run ? 1 : 0;

  // Up-to-date and unneeded tasks are done at once; linked and stored ones once taken.
  for (std::size_t i = 0; i < n; ++i) {
    const TaskDecision& d = decisions[i];
    if (d.run) continue;
    if (d.source == TaskSource::deferred) {
      state[i] = State::blocked;
      ++result.deferred;
      log << "  not run " << tasks_[i].label << ": " << d.reason << "\n";
      continue;
    }
    if (d.source == TaskSource::linked || d.source == TaskSource::stored) {
      try {
        fs::create_directories(tasks_[i].dir);
        take(tasks_[i], d);
        Manifest m;
        read_manifest(tasks_[i].dir, tasks_[i].stage, m);
        record_index_only(tasks_[i], m);
      } catch (const std::exception& e) {
        state[i] = State::failed;
        ++result.failed;
        result.failures.push_back(tasks_[i].label + ": " + e.what());
        log << "  FAILED " << tasks_[i].label << ": " << e.what() << "\n";
        continue;
      }
      (d.source == TaskSource::linked ? result.linked : result.stored) += 1;
    }
    state[i] = State::done;
    ++result.skipped;
    log << "  skip " << tasks_[i].label << ": " << d.reason << "\n";
  }
  log.flush();

  auto ended = [&](int d) { return state[d] == State::done || state[d] == State::failed || state[d] == State::blocked; };
  auto ready = [&](std::size_t i) {
    if (state[i] != State::waiting) return false;
    for (int d : tasks_[i].deps)
      if (tasks_[i].after_failures ? !ended(d) : state[d] != State::done) return false;
    return true;
  };
  auto block_dependents = [&](std::size_t failed_index) {
    // Tasks after a failed or blocked one that depend on it cannot run (unless they run
    // after failures too).
    for (std::size_t j = failed_index + 1; j < n; ++j) {
      if (state[j] != State::waiting || tasks_[j].after_failures) continue;
      for (int d : tasks_[j].deps)
        if (state[d] == State::failed || state[d] == State::blocked) {
          state[j] = State::blocked;
          // What a member left out by --members leads to is left out too, not failed.
          ++(tasks_[j].deferred || decisions[d].source == TaskSource::deferred ? result.deferred : result.not_run);
          log << "  not run " << tasks_[j].label << ": " << tasks_[d].label << " did not finish\n";
          break;
        }
    }
  };
  for (std::size_t i = 0; i < n; ++i)
    if (state[i] == State::failed || state[i] == State::blocked) block_dependents(i);

  // Progress lines carry the task's short name when several tasks may run at once.
  const bool name_lines = jobs > 1 && n_to_run > 1;
  fs::path root;
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path d = tasks_[i].dir.lexically_normal();
    if (i == 0) {
      root = d;
      continue;
    }
    fs::path common;
    for (auto a = root.begin(), b = d.begin(); a != root.end() && b != d.end() && *a == *b; ++a, ++b) common /= *a;
    root = common;
  }
  std::vector<fs::path> dirs;
  for (const Task& t : tasks_)
    if (t.stage == "derive") dirs.push_back(t.dir);  // one per member, in the member's folder
  const std::string member_prefix = member_folder_prefix(dirs, root);

  std::vector<std::thread> workers;
  std::unique_lock<std::mutex> lock(mu);
  for (;;) {
    const bool stopping = stop && stop();
    for (std::size_t i = 0; i < n && running < jobs && !stopping; ++i) {
      if (!ready(i)) continue;
      state[i] = State::running;
      ++running;
      ++started;
      log << "[" << started << "/" << n_to_run << "] " << tasks_[i].label << ": " << decisions[i].reason
          << "\n";
      log.flush();
      workers.emplace_back([&, i] {
        const Task& t = tasks_[i];
        std::string error;
        bool partial = false;  // ran after failures with an upstream task unfinished
        Stopwatch clock;
        try {
          std::unique_lock<std::mutex> ex(exclusive_mu, std::defer_lock);
          if (t.exclusive) ex.lock();
          fs::create_directories(t.dir);
          std::vector<std::string> also_wrote;
          // An MPI run's split task: on this process's group, or run whole by another group.
          const bool split = t.split && split_.start;
          const distributed::Communicator* here =
              split ? split_.start(static_cast<int>(i), decisions[i].inputs_hash, &also_wrote) : nullptr;
          if (!split || here) {
            struct Release {  // the group takes the next task however this one ends
              const SplitRun* split;
              ~Release() {
                if (split) split->finish();
              }
            } release{split ? &split_ : nullptr};
            const TaskLog task_log(t.dir / (t.stage + ".log"),
                                   name_lines ? "[" + task_short_name(t.dir, t.stage, root, member_prefix) + "] " : std::string());
            // A split task's processes each have the threads of one (the split is by groups).
            TaskContext ctx{t, split ? threads : threads_per_task, decisions[i].inputs_hash, stop, &also_wrote, {}, {},
                            task_log.stream()};
            ctx.processes = here;
            {
              std::lock_guard<std::mutex> g(mu);
              for (int d : t.deps) {
                ctx.upstream_hashes.push_back(decisions[d].inputs_hash);
                ctx.upstream_done.push_back(state[d] == State::done);
                partial = partial || state[d] != State::done;
              }
            }
            try {
              t.action(ctx);
            } catch (const StoppedError&) {
              throw;  // the processes stop together (their stop requests are summed)
            } catch (const std::exception& e) {
              if (split) split_.abort(t.label + ": " + e.what());
              throw;
            }
          }
          for (const auto& o : t.outputs)
            if (!fs::exists(t.dir / o)) throw CheckError("stage did not write " + o);
          Manifest m;
          m.stage = t.stage;
          m.version = std::string(version());
          m.commit = std::string(commit());
          m.inputs_hash = decisions[i].inputs_hash;
          m.outputs = t.outputs;
          for (auto& f : also_wrote)
            if (std::find(m.outputs.begin(), m.outputs.end(), f) == m.outputs.end()) m.outputs.push_back(std::move(f));
          m.wall_s = clock.seconds();
          m.threads = threads_per_task;
          m.finished_utc = utc_now_iso8601();
          if (partial) {
            // Its outputs have gaps (a summary of failed or left-out members): no manifest,
            // so the next run writes it again even if the gaps are then filled from the
            // store or by another process, which would not make it rerun by itself.
            fs::remove(manifest_path(t.dir, t.stage));
          } else {
            write_manifest(t.dir, m);
            record(t, m);
          }
        } catch (const std::exception& e) {
          error = e.what();
        }
        std::lock_guard<std::mutex> g(mu);
        --running;
        if (error.empty()) {
          state[i] = State::done;
          ++result.ran;
          log << "  done " << t.label << " in " << clock.seconds() << " s"
              << (partial ? " (with gaps: written again by the next run)" : "") << "\n";
        } else {
          state[i] = State::failed;
          ++result.failed;
          result.failures.push_back(t.label + ": " + error);
          log << "  FAILED " << t.label << ": " << error << "\n";
          block_dependents(i);
        }
        log.flush();
        cv.notify_all();
      });
    }
    if (running == 0 && stopping) {  // what is left does not start
      for (std::size_t i = 0; i < n; ++i)
        if (state[i] == State::waiting) {
          state[i] = State::blocked;
          ++result.not_run;
          log << "  not run " << tasks_[i].label << ": stopped on request\n";
        }
      break;
    }
    if (running == 0) {
      bool left = false;
      for (std::size_t i = 0; i < n; ++i) left = left || ready(i);
      if (!left) break;
      continue;
    }
    cv.wait(lock);
  }
  lock.unlock();
  for (auto& w : workers) w.join();
  return result;
}

std::vector<std::string> Pipeline::run_split_task(int i, const std::string& inputs_hash, int threads,
                                                  const distributed::Communicator& processes,
                                                  const std::function<bool()>& stop, bool leads) const {
  const Task& t = tasks_.at(static_cast<std::size_t>(i));
  std::vector<std::string> also_wrote;
  std::unique_ptr<TaskLog> log;
  if (leads) {
    fs::create_directories(t.dir);
    log = std::make_unique<TaskLog>(t.dir / (t.stage + ".log"), "[" + t.label + "] ");
  }
  std::FILE* discard = leads ? nullptr : std::fopen("/dev/null", "w");
  if (!leads && !discard) throw IoError("/dev/null: cannot open");
  TaskContext ctx{t, threads, inputs_hash, stop, &also_wrote, {}, {}, leads ? log->stream() : discard};
  ctx.processes = &processes;
  try {
    t.action(ctx);
  } catch (...) {
    if (discard) std::fclose(discard);
    throw;
  }
  if (discard) std::fclose(discard);
  return also_wrote;
}

}  // namespace dynstab::app
