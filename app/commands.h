#pragma once
// Subcommand registration. Each command family lives in its own cmd_*.cc file and adds its
// subcommands to the root CLI11 app; main.cc wires them together and maps errors to exit codes
// (InputError -> 2, anything else -> 1).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dsgx::app {

// Options shared by every subcommand (set on the root app).
struct GlobalOptions {
  std::string config_file;            // --config FILE (YAML or JSON)
  std::vector<std::string> overrides; // --set key=value, repeatable
  std::string log_level = "info";     // --log-level
};

// The effective configuration document: the defaults of every component, then --config,
// then each --set, validated against every component's Config (unknown keys fail).
nlohmann::json effectiveConfig(const GlobalOptions& options);

// The command being run, set by the subcommand's callback; main() executes it after parsing.
using Action = std::function<int()>;

struct AppContext {
  GlobalOptions global;
  Action action;
};

void registerConfigCommands(CLI::App& root, AppContext& ctx);
void registerSceneCommands(CLI::App& root, AppContext& ctx);
void registerSpectralCommands(CLI::App& root, AppContext& ctx);
void registerExploreCommand(CLI::App& root, AppContext& ctx);
void registerCompareCommand(CLI::App& root, AppContext& ctx);
void registerMapCommand(CLI::App& root, AppContext& ctx);
void registerTestCommand(CLI::App& root, AppContext& ctx);
void registerRenderCommand(CLI::App& root, AppContext& ctx);
void registerEvalCommand(CLI::App& root, AppContext& ctx);
void registerViewCommand(CLI::App& root, AppContext& ctx);
void registerServeCommand(CLI::App& root, AppContext& ctx);

}  // namespace dsgx::app
