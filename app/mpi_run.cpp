// A run of the pipeline over the processes of an MPI job (mpi_run.hpp).
#include "mpi_run.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "dynstab/errors.hpp"
#include "stop_request.hpp"

namespace dynstab::app {

namespace {
constexpr int finished = -1;  // the task index that says the pipeline has ended
constexpr int task_tag = 1, reply_tag = 2;
constexpr int ran = 0, stopped = 1;

/// "a\nb\n" from {"a", "b"}, and back: the files a task wrote besides its outputs.
std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) out.push_back(text.substr(at, nl - at));
  return out;
}

[[noreturn]] void abort_job(const std::string& what) {
  std::fprintf(stderr,
               "dynstab: error: %s\ndynstab: the other processes of this split task cannot be told where they wait: "
               "ending the MPI job (what finished stays; the same command continues)\n",
               what.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}
}  // namespace

bool launched_by_mpi() {
  // Open MPI's mpirun, MPICH and Intel MPI's hydra (PMI), Slurm's srun (PMIx, PMI2).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "SLURM_PMIX_MAPPING_SERV"})
    if (std::getenv(v)) return true;
  // srun of several tasks without an MPI plugin: each process would run the whole command
  // alone, writing the same files at once.
  const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
  if (tasks && std::atoi(tasks) > 1)
    throw InputError("started by srun as one of " + std::string(tasks) +
                     " tasks without MPI (no PMI in the environment): run it as `srun --mpi=pmix ...`, or with "
                     "--ntasks=1");
  return false;
}

MpiRun::MpiRun(int* argc, char*** argv, int groups) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided);
  world_ = std::make_unique<distributed::Communicator>(MPI_COMM_WORLD);
  const int needed = groups > 1 ? MPI_THREAD_MULTIPLE : MPI_THREAD_SERIALIZED;
  if (provided < needed) {
    if (rank() == 0)
      std::fprintf(stderr, "dynstab: error: this MPI library gives thread level %d, -j %d needs %d\n", provided, groups,
                   needed);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  if (groups > size()) {
    MPI_Finalize();
    throw InputError("-j " + std::to_string(groups) + " under mpirun with " + std::to_string(size()) +
                     " processes: each of the " + std::to_string(groups) +
                     " groups that run tasks at once needs at least one process");
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &control_);
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &on_node_);
  MPI_Comm_free(&node);
  // Groups of consecutive ranks, as even as the count allows: group g holds the ranks r
  // with r·groups/size = g, its rank 0 the first of them.
  const int color = rank() * groups / size();
  MPI_Comm_split(MPI_COMM_WORLD, color, rank(), &group_comm_);
  MPI_Comm_dup(group_comm_, &group_control_);
  group_ = std::make_unique<distributed::Communicator>(group_comm_);
  for (int r = 0, g = -1; r < size(); ++r)
    if (r * groups / size() != g) g = r * groups / size(), leaders_.push_back(r);
  busy_.assign(leaders_.size(), 0);
}

MpiRun::~MpiRun() {
  group_.reset();
  world_.reset();
  for (MPI_Comm* c : {&group_control_, &group_comm_, &control_})
    if (*c != MPI_COMM_NULL) MPI_Comm_free(c);
  MPI_Finalize();
}

void MpiRun::wait(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void MpiRun::lead(Pipeline& p) {
  SplitRun split;
  split.start = [this](int task, const std::string& hash, std::vector<std::string>* also_wrote)
      -> const distributed::Communicator* {
    std::size_t g = 0;
    {
      std::unique_lock<std::mutex> lock(mu_);  // at most -j tasks run at once: a group is free
      freed_.wait(lock, [&] {
        for (g = 0; g < busy_.size(); ++g)
          if (!busy_[g]) return true;
        return false;
      });
      busy_[g] = 1;
    }
    int header[2] = {task, static_cast<int>(hash.size())};
    std::string text = hash;
    if (g == 0) {  // this process's group: its others start the task, this thread runs it with them
      MPI_Request request;
      MPI_Ibcast(header, 2, MPI_INT, 0, group_control_, &request);  // they wait on it without spinning
      wait(request);
      MPI_Bcast(text.data(), header[1], MPI_CHAR, 0, group_control_);
      return group_.get();
    }
    // Another group runs it whole; its rank 0 answers how it ended and what else it wrote.
    const int leader = leaders_[g];
    MPI_Send(header, 2, MPI_INT, leader, task_tag, control_);
    MPI_Send(text.data(), header[1], MPI_CHAR, leader, task_tag, control_);
    int reply[2] = {ran, 0};
    MPI_Request request;
    MPI_Irecv(reply, 2, MPI_INT, leader, reply_tag, control_, &request);
    wait(request);
    std::string files(static_cast<std::size_t>(reply[1]), '\0');
    MPI_Irecv(files.data(), reply[1], MPI_CHAR, leader, reply_tag, control_, &request);
    wait(request);
    {
      std::lock_guard<std::mutex> lock(mu_);
      busy_[g] = 0;
    }
    freed_.notify_all();
    if (reply[0] == stopped) throw StoppedError("stopped on request (group " + std::to_string(g) + ")");
    *also_wrote = split_lines(files);
    return nullptr;
  };
  split.finish = [this] {
    {
      std::lock_guard<std::mutex> lock(mu_);
      busy_[0] = 0;
    }
    freed_.notify_all();
  };
  split.abort = [](const std::string& failure) { abort_job(failure); };
  p.set_split_run(std::move(split));
}

void MpiRun::finish() const {
  int header[2] = {finished, 0};
  for (std::size_t g = 1; g < leaders_.size(); ++g) MPI_Send(header, 2, MPI_INT, leaders_[g], task_tag, control_);
  MPI_Request request;
  MPI_Ibcast(header, 2, MPI_INT, 0, group_control_, &request);
  wait(request);
}

void MpiRun::follow(const Pipeline& p, int threads) const {
  if (group_->rank() == 0) serve(p, threads);
  else join(p, threads);
}

void MpiRun::serve(const Pipeline& p, int threads) const {
  for (;;) {
    int header[2] = {finished, 0};
    MPI_Request request;
    MPI_Irecv(header, 2, MPI_INT, 0, task_tag, control_, &request);
    wait(request);
    std::string hash(static_cast<std::size_t>(std::max(header[1], 0)), '\0');
    if (header[0] != finished) MPI_Recv(hash.data(), header[1], MPI_CHAR, 0, task_tag, control_, MPI_STATUS_IGNORE);
    MPI_Ibcast(header, 2, MPI_INT, 0, group_control_, &request);  // the group's others start it too (or finish)
    wait(request);
    if (header[0] == finished) return;
    MPI_Bcast(hash.data(), header[1], MPI_CHAR, 0, group_control_);
    int reply[2] = {ran, 0};
    std::string files;
    try {
      files = joined(p.run_split_task(header[0], hash, threads, *group_, stop_requested, true));
    } catch (const StoppedError&) {
      reply[0] = stopped;  // every process of the group stopped at the same iteration
    } catch (const std::exception& e) {
      abort_job(p.tasks().at(static_cast<std::size_t>(header[0])).label + " (rank " + std::to_string(rank()) +
                "): " + e.what());
    }
    reply[1] = static_cast<int>(files.size());
    MPI_Send(reply, 2, MPI_INT, 0, reply_tag, control_);
    MPI_Send(files.data(), reply[1], MPI_CHAR, 0, reply_tag, control_);
  }
}

void MpiRun::join(const Pipeline& p, int threads) const {
  for (;;) {
    int header[2] = {finished, 0};
    MPI_Request request;
    MPI_Ibcast(header, 2, MPI_INT, 0, group_control_, &request);
    wait(request);
    if (header[0] == finished) return;
    std::string hash(static_cast<std::size_t>(header[1]), '\0');
    MPI_Bcast(hash.data(), header[1], MPI_CHAR, 0, group_control_);
    try {
      p.run_split_task(header[0], hash, threads, *group_, stop_requested, false);
    } catch (const StoppedError&) {
      // Every process of the group stopped at the same iteration; its rank 0 says so.
    } catch (const std::exception& e) {
      abort_job(p.tasks().at(static_cast<std::size_t>(header[0])).label + " (rank " + std::to_string(rank()) +
                "): " + e.what());
    }
  }
}

}  // namespace dynstab::app
