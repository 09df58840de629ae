#include "task_log.hpp"

#include <mutex>

#include "dynstab/errors.hpp"

namespace dynstab::app {
namespace {

// One lock for the terminal: a line is written whole, never interleaved with another's.
std::mutex& terminal_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

struct TaskLog::Sink {
  std::FILE* file = nullptr;
  std::string prefix;
  std::string pending;  // the part of a line not ended yet

  void emit(const std::string& line) {
    std::fwrite(line.data(), 1, line.size(), file);
    std::fflush(file);
    std::lock_guard<std::mutex> g(terminal_mutex());
    const std::string out = prefix + line;
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fflush(stdout);
  }
  void write(const char* data, std::size_t size) {
    pending.append(data, size);
    std::size_t start = 0;
    for (std::size_t nl = pending.find('\n'); nl != std::string::npos; nl = pending.find('\n', start)) {
      emit(pending.substr(start, nl + 1 - start));
      start = nl + 1;
    }
    pending.erase(0, start);
  }
  void finish() {
    if (!pending.empty()) emit(pending + "\n");
    pending.clear();
  }
};

TaskLog::TaskLog(const std::filesystem::path& file, std::string prefix) {
  std::FILE* f = std::fopen(file.c_str(), "a");
  if (!f) throw IoError(file.string() + ": cannot open the task's log");
  sink_ = new Sink{f, std::move(prefix), {}};
  cookie_io_functions_t io{};
  io.write = [](void* cookie, const char* data, std::size_t size) -> ssize_t {
    static_cast<Sink*>(cookie)->write(data, size);
    return static_cast<ssize_t>(size);
  };
  stream_ = fopencookie(sink_, "w", io);
  if (!stream_) {
    std::fclose(f);
    delete sink_;
    throw IoError(file.string() + ": cannot open the task's log stream");
  }
  setvbuf(stream_, nullptr, _IOLBF, 0);  // whole lines to the sink as they end
}

TaskLog::~TaskLog() {
  std::fclose(stream_);  // flushes into the sink
  sink_->finish();
  std::fclose(sink_->file);
  delete sink_;
}

namespace {

std::filesystem::path relative_to(const std::filesystem::path& dir, const std::filesystem::path& root) {
  std::filesystem::path rel = dir.lexically_normal().lexically_relative(root.lexically_normal());
  if (rel.empty() || *rel.begin() == "..") return dir.filename();
  return rel == "." ? std::filesystem::path() : rel;
}

}  // namespace

std::string member_folder_prefix(const std::vector<std::filesystem::path>& task_dirs,
                                 const std::filesystem::path& root) {
  std::string common;
  bool first = true;
  for (const auto& d : task_dirs) {
    const std::filesystem::path rel = relative_to(d, root);
    if (rel.empty()) continue;
    const std::string top = rel.begin()->string();
    if (top.find('-') == std::string::npos) continue;
    if (first) {
      common = top;
      first = false;
      continue;
    }
    std::size_t k = 0;
    while (k < common.size() && k < top.size() && common[k] == top[k]) ++k;
    common.resize(k);
  }
  const std::size_t dash = common.rfind('-');
  return dash == std::string::npos ? std::string() : common.substr(0, dash + 1);
}

std::string task_short_name(const std::filesystem::path& task_dir, const std::string& stage,
                            const std::filesystem::path& root, const std::string& member_prefix) {
  const std::filesystem::path rel = relative_to(task_dir, root);
  std::string out;
  for (const auto& part : rel) {
    std::string p = part.string();
    if (out.empty() && !member_prefix.empty() && p.size() > member_prefix.size() &&
        p.compare(0, member_prefix.size(), member_prefix) == 0)
      p = p.substr(member_prefix.size());
    out += (out.empty() ? "" : "/") + p;
  }
  // Geometry, mesh, derive and summary write into the member's folder itself.
  const std::string last = rel.empty() ? std::string() : rel.filename().string();
  if (last != stage && last.rfind(stage + "_", 0) != 0) out += (out.empty() ? "" : "/") + stage;
  return out;
}

}  // namespace dynstab::app
