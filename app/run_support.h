#pragma once
// Pieces shared by the commands that run the robot (`dsgx map`, `dsgx explore`).
#include <atomic>
#include <string>

#include "app_config.h"
#include "dsgx/builder/mapping_session.h"

namespace dsgx::app {

// The bundled scene index.json marks as the default.
std::string defaultSceneName();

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
