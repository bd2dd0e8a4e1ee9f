#include "compare_pool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "dsgx/core/io.h"
#include "dsgx/core/log.h"

extern char** environ;

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t index = 0;
  Clock::time_point start;
};

// Starts one run; returns its pid, or -1 with `exit.error` set.
pid_t spawnRun(const CompareRun& run, const fs::path& run_dir, RunExit& exit) {
  std::error_code ec;
  fs::remove_all(run_dir, ec);
  fs::create_directories(run_dir, ec);
  if (ec) {
    exit.error = "cannot create " + run_dir.string() + ": " + ec.message();
    return -1;
  }
  const std::string log = (run_dir / kRunLogFile).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const auto& a : run.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    exit.error = "cannot start " + run.argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  exit.launched = true;
  return pid;
}

void recordExit(const CompareRun& run, const fs::path& run_dir, const RunExit& exit) {
  nlohmann::json j = {{"exit_code", exit.exit_code}, {"signal", exit.signal},
                      {"wall_time_s", exit.wall_time_s}, {"command", run.commandLine()},
                      {"portable_command", run.portableCommand()}};
  if (!exit.error.empty()) j["error"] = exit.error;
  try {
    core::writeFileAtomic(run_dir / kRunStatusFile, j.dump(2) + "\n");
  } catch (const std::exception& e) {
    DSGX_WARN("compare: {}", e.what());
  }
}

}  // namespace

bool runExitedCleanly(const CompareRun& run, const fs::path& dir) {
  const fs::path status = dir / run.out / kRunStatusFile;
  if (!fs::is_regular_file(status)) return false;
  try {
    const auto j = nlohmann::json::parse(core::readFile(status));
    if (j.value("exit_code", -1) != 0 || j.value("signal", 0) != 0) return false;
    if (j.contains("portable_command"))
      return j["portable_command"].get<std::string>() == run.portableCommand();
    const std::string command = j.value("command", std::string());  // older statuses
    return command == run.commandLine() ||
           (!run.manifest_command.empty() && command == run.manifest_command);
  } catch (const std::exception&) {
    return false;  // unreadable: the run is done again
  }
}

std::vector<RunExit> runProcessPool(const std::vector<CompareRun>& runs, const fs::path& dir,
                                    const PoolOptions& options) {
  std::vector<RunExit> exits(runs.size());
  std::map<pid_t, Running> running;
  const unsigned jobs = std::max(1u, options.jobs);
  std::size_t next = 0, finished = 0;
  bool stopping = false;
  while (finished < runs.size()) {
    if (!stopping && options.interrupted()) {
      stopping = true;
      for (const auto& [pid, r] : running) ::kill(pid, SIGINT);
    }
    while (!stopping && next < runs.size() && running.size() < jobs) {
      const std::size_t i = next++;
      const fs::path run_dir = dir / runs[i].out;
      const pid_t pid = spawnRun(runs[i], run_dir, exits[i]);
      if (pid < 0) {
        recordExit(runs[i], run_dir, exits[i]);
        options.on_progress(++finished, runs.size());
      } else {
        running[pid] = {i, Clock::now()};
      }
    }
    if (stopping && running.empty()) {
      for (; next < runs.size(); ++next) {
        exits[next].error = "not started (interrupted)";
        recordExit(runs[next], dir / runs[next].out, exits[next]);
      }
      break;
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    RunExit& e = exits[it->second.index];
    e.wall_time_s = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    const CompareRun& run = runs[it->second.index];
    recordExit(run, dir / run.out, e);
    running.erase(it);
    options.on_progress(++finished, runs.size());
  }
  return exits;
}

}  // namespace dsgx::app
