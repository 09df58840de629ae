#include "pipeline.hpp"

#include <condition_variable>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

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

std::vector<TaskDecision> Pipeline::plan(const std::set<std::string>& force) const {
  std::vector<TaskDecision> out(tasks_.size());
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const Task& t = tasks_[i];
    std::string chain = "dynstab " + std::string(version()) + "\nstage " + t.stage + "\nparameters " +
                        t.parameters + "\n";
    std::string upstream_reruns;
    for (int d : t.deps) {
      chain += "upstream " + out[d].inputs_hash + "\n";
      if (out[d].run && upstream_reruns.empty()) upstream_reruns = tasks_[d].label;
    }
    TaskDecision& dec = out[i];
    dec.inputs_hash = sha256_hex(chain);
    Manifest m;
    if (force.count(t.stage)) {
      dec = {true, "forced (--force " + t.stage + ")", dec.inputs_hash};
    } else if (!upstream_reruns.empty()) {
      dec = {true, "upstream " + upstream_reruns + " reruns", dec.inputs_hash};
    } else if (!read_manifest(t.dir, t.stage, m)) {
      dec = {true, "no manifest in " + t.dir.string(), dec.inputs_hash};
    } else if (m.inputs_hash != dec.inputs_hash) {
      dec = {true, "parameters or inputs changed", dec.inputs_hash};
    } else {
      dec = {false, "up to date", dec.inputs_hash};
      for (const auto& o : t.outputs)
        if (!fs::exists(t.dir / o)) {
          dec = {true, "output " + o + " missing", dec.inputs_hash};
          break;
        }
    }
  }
  return out;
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

  // Skipped tasks are done at once.
  for (std::size_t i = 0; i < n; ++i)
    if (!decisions[i].run) {
      state[i] = State::done;
      ++result.skipped;
      log << "  skip " << tasks_[i].label << ": up to date\n";
    }
  log.flush();

  auto ready = [&](std::size_t i) {
    if (state[i] != State::waiting) return false;
    for (int d : tasks_[i].deps)
      if (state[d] != State::done) return false;
    return true;
  };
  auto block_dependents = [&](std::size_t failed_index) {
    // Tasks after a failed or blocked one that depend on it cannot run.
    for (std::size_t j = failed_index + 1; j < n; ++j) {
      if (state[j] != State::waiting) continue;
      for (int d : tasks_[j].deps)
        if (state[d] == State::failed || state[d] == State::blocked) {
          state[j] = State::blocked;
          ++result.not_run;
          log << "  not run " << tasks_[j].label << ": " << tasks_[d].label << " did not finish\n";
          break;
        }
    }
  };

  std::vector<std::thread> workers;
  std::unique_lock<std::mutex> lock(mu);
  for (;;) {
    bool any_waiting = false;
    const bool stopping = stop && stop();
    for (std::size_t i = 0; i < n && running < jobs && !stopping; ++i) {
      if (!ready(i)) {
        any_waiting = any_waiting || state[i] == State::waiting;
        continue;
      }
      state[i] = State::running;
      ++running;
      ++started;
      log << "[" << started << "/" << n_to_run << "] " << tasks_[i].label << ": " << decisions[i].reason
          << "\n";
      log.flush();
      workers.emplace_back([&, i] {
        const Task& t = tasks_[i];
        std::string error;
        Stopwatch clock;
        try {
          std::unique_lock<std::mutex> ex(exclusive_mu, std::defer_lock);
          if (t.exclusive) ex.lock();
          fs::create_directories(t.dir);
          t.action(TaskContext{t, threads_per_task, decisions[i].inputs_hash, stop});
          for (const auto& o : t.outputs)
            if (!fs::exists(t.dir / o)) throw CheckError("stage did not write " + o);
          Manifest m;
          m.stage = t.stage;
          m.version = std::string(version());
          m.inputs_hash = decisions[i].inputs_hash;
          m.outputs = t.outputs;
          m.wall_s = clock.seconds();
          m.finished_utc = utc_now_iso8601();
          write_manifest(t.dir, m);
        } catch (const std::exception& e) {
          error = e.what();
        }
        std::lock_guard<std::mutex> g(mu);
        --running;
        if (error.empty()) {
          state[i] = State::done;
          ++result.ran;
          log << "  done " << t.label << " in " << clock.seconds() << " s\n";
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
    (void)any_waiting;
    cv.wait(lock);
  }
  lock.unlock();
  for (auto& w : workers) w.join();
  return result;
}

}  // namespace dynstab::app
