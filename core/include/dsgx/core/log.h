#pragma once
// Thin logging macros over spdlog. Verbosity is set once by the application
// (`setLogLevel`, the CLI's --log-level); libraries only log.
//
// The macros call spdlog's default logger directly rather than SPDLOG_DEBUG & co.: those are
// compiled out below SPDLOG_ACTIVE_LEVEL (info unless every translation unit is built with
// another), which silently made --log-level debug print nothing. Every level is compiled in;
// the runtime level filters (one comparison per call under the active level).
#include <spdlog/spdlog.h>

#include <string_view>

#define DSGX_DEBUG(...) ::spdlog::debug(__VA_ARGS__)
#define DSGX_INFO(...) ::spdlog::info(__VA_ARGS__)
#define DSGX_WARN(...) ::spdlog::warn(__VA_ARGS__)
#define DSGX_ERROR(...) ::spdlog::error(__VA_ARGS__)

namespace dsgx::core {

// Accepts trace, debug, info, warn, error, off. Throws InputError on anything else.
void setLogLevel(std::string_view level);

// Logs go to stderr so that stdout stays clean for machine-readable output (--json).
void initLogging();

}  // namespace dsgx::core
