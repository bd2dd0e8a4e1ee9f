#pragma once
// Pieces shared by the commands that run the robot (`dsgx map`, `dsgx explore`).
#include <atomic>
#include <string>

#include "app_config.h"
#include "dsgx/builder/mapping_session.h"

namespace dsgx::app {

// The bundled scene index.json marks as the default.
std::string defaultSceneName();

// Checks, before any work starts, that the output folder `dir` given by `option` can be made
// (the nearest existing one of it and its parents is a folder), so that a run of minutes does
// not fail at its end; throws InputError naming both otherwise. Creates nothing.
void checkOutputFolder(const std::string& dir, const std::string& option = "--out");

// The session configuration out of the application's sections.
builder::SessionConfig sessionConfig(const AppConfig& config, const mesh::Scene& scene);

// While alive, SIGINT and SIGTERM set a flag instead of killing the process, so that a run
// stops at the next frame and still writes complete outputs. Restores the default handlers.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  bool interrupted() const;
};

// Exit code of an interrupted run (128 + SIGINT).
inline constexpr int kInterruptedExitCode = 130;

}  // namespace dsgx::app
