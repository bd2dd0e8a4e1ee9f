#pragma once
// The local process pool of `dsgx compare`: runs the manifest's commands as independent
// processes (posix_spawn), at most `jobs` at a time, each with stdin from /dev/null and its
// stdout and stderr in <dir>/<run.out>/log.txt; after each exit it writes
// <dir>/<run.out>/run_status.json ({"exit_code", "signal", "wall_time_s", "command"}) so that
// `--collect` can tell a failed process from missing outputs.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "compare_manifest.h"

namespace dsgx::app {

inline constexpr const char* kRunLogFile = "log.txt";
inline constexpr const char* kRunStatusFile = "run_status.json";

struct RunExit {
  bool launched = false;
  int exit_code = -1;      // -1 when killed by a signal or never launched
  int signal = 0;          // the terminating signal, 0 if none
  double wall_time_s = 0.0;
  std::string error;       // why it could not be launched
};

struct PoolOptions {
  unsigned jobs = 1;
  // Polled between exits: once true, no new run starts and the running ones get SIGINT (they
  // stop at their next frame and still write their outputs).
  std::function<bool()> interrupted = [] { return false; };
  // Called after each exit with (runs finished, total).
  std::function<void(std::size_t, std::size_t)> on_progress = [](std::size_t, std::size_t) {};
};

// Whether `run` already finished in <dir>/<run.out>: its run_status.json records exit code 0
// for the same command line (a manifest re-planned with other options runs again).
bool runExitedCleanly(const CompareRun& run, const std::filesystem::path& dir);

// Each run's folder is emptied first (stale outputs of an earlier comparison must not pass
// for this one's). Returns one RunExit per run, in order.
std::vector<RunExit> runProcessPool(const std::vector<CompareRun>& runs,
                                    const std::filesystem::path& dir, const PoolOptions& options);

}  // namespace dsgx::app
