// dsgx — active spatial perception over 3D scene graphs. Command-line entry point.
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.h"
#include "dsgx/core/error.h"
#include "dsgx/core/log.h"
#include "dsgx/version.h"

int main(int argc, char** argv) {
  using namespace dsgx;
  core::initLogging();
  CLI::App root{"dsgx: explore indoor scenes and build hierarchical 3D scene graphs", "dsgx"};
  root.require_subcommand(1);
  root.set_version_flag("--version", std::string("dsgx ") + kVersion);
  app::AppContext ctx;
  root.add_option("--config", ctx.global.config_file, "YAML or JSON configuration file");
  root.add_option("--set", ctx.global.overrides,
                  "Override one configuration key, e.g. --set import.up=y (repeatable)");
  root.add_option("--log-level", ctx.global.log_level, "trace, debug, info, warn, error, off");

  app::registerSceneCommands(root, ctx);
  app::registerConfigCommands(root, ctx);
  app::registerSpectralCommands(root, ctx);
  app::registerRenderCommand(root, ctx);
  app::registerMapCommand(root, ctx);
  app::registerExploreCommand(root, ctx);
  app::registerCompareCommand(root, ctx);
  app::registerEvalCommand(root, ctx);
  app::registerViewCommand(root, ctx);
  app::registerServeCommand(root, ctx);
  app::registerTestCommand(root, ctx);

  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = root.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    core::setLogLevel(ctx.global.log_level);
    return ctx.action ? ctx.action() : 0;
  } catch (const InputError& e) {
    DSGX_ERROR("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    DSGX_ERROR("internal error: {}", e.what());
    return 1;
  }
}
