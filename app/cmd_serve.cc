// `dsgx serve DIR`: serves an exploration's output folder (dsg.json, mesh.ply, ...) and the
// browser viewer over HTTP (cpp-httplib) and prints the URL that opens the folder's scene
// graph in it. Binds to 127.0.0.1 by default; `--port 0` takes any free port. Runs until
// SIGINT/SIGTERM.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <httplib.h>

#include "commands.h"
#include "dsgx/core/error.h"
#include "dsgx/core/log.h"
#include "dsgx/viewer_dir.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct ServeOptions {
  std::string dir;
  std::string host = "127.0.0.1";
  int port = 8080;                  // 0 = any free port
  std::string viewer_dir = kViewerDir;
};

httplib::Server* g_server = nullptr;

extern "C" void stopServer(int /*signal*/) {
  if (g_server != nullptr) g_server->stop();
}

// The viewer bundle directory, or a runtime error saying how to build it.
fs::path checkViewer(const std::string& dir) {
  const fs::path path(dir);
  if (!fs::is_regular_file(path / "index.html") || !fs::is_regular_file(path / "viewer.js")) {
    throw std::runtime_error(fmt::format(
        "the browser viewer is not built in {} (run scripts/build-viewer {}; it needs node and npm)",
        path.string(), path.string()));
  }
  return path;
}

int runServe(const ServeOptions& opt) {
  const fs::path dir(opt.dir);
  if (!fs::is_directory(dir))
    throw InputError(fmt::format("serve: '{}' is not a directory", opt.dir));
  if (!fs::is_regular_file(dir / "dsg.json"))
    throw InputError(fmt::format("serve: no dsg.json in {} (serve the output folder of "
                                 "`dsgx explore` or `dsgx map`)", dir.string()));
  const fs::path viewer = checkViewer(opt.viewer_dir);

  httplib::Server server;
  // Viewer files first, then the data folder: both at the root, so the page's relative URLs
  // (?dsg=dsg.json) reach the folder.
  if (!server.set_mount_point("/", viewer.string()) || !server.set_mount_point("/", dir.string()))
    throw std::runtime_error("serve: cannot mount the viewer or the data folder");
  server.set_file_extension_and_mimetype_mapping("ply", "application/octet-stream");
  server.set_file_extension_and_mimetype_mapping("tum", "text/plain");
  server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    DSGX_DEBUG("serve: {} {} -> {}", req.method, req.path, res.status);
  });

  int port = opt.port;
  if (port == 0) {
    port = server.bind_to_any_port(opt.host);
  } else if (!server.bind_to_port(opt.host, port)) {
    port = -1;
  }
  if (port < 0)
    throw InputError(fmt::format("serve: cannot listen on {}:{} (in use, or not an address of "
                                 "this machine)", opt.host, opt.port));

  const bool has_mesh = fs::is_regular_file(dir / "mesh.ply");
  std::cout << fmt::format("http://{}:{}/?dsg=dsg.json{}", opt.host, port,
                           has_mesh ? "&mesh=mesh.ply" : "")
            << std::endl;
  DSGX_INFO("serving {} and the viewer {}; Ctrl-C stops", dir.string(), viewer.string());

  g_server = &server;
  std::signal(SIGINT, stopServer);
  std::signal(SIGTERM, stopServer);
  const bool ok = server.listen_after_bind();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_server = nullptr;
  return ok ? 0 : 1;
}

}  // namespace

void registerServeCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("serve", "Serve an output folder and the browser viewer on localhost");
  auto opt = std::make_shared<ServeOptions>();
  cmd->add_option("DIR", opt->dir, "Output folder of dsgx explore / map (holds dsg.json)")->required();
  cmd->add_option("--port", opt->port, "TCP port (0 = any free port)")->check(CLI::Range(0, 65535));
  cmd->add_option("--host", opt->host, "Address to listen on");
  cmd->add_option("--viewer-dir", opt->viewer_dir, "Viewer bundle directory (default: this build's)");
  cmd->callback([&ctx, opt]() { ctx.action = [opt]() { return runServe(*opt); }; });
}

}  // namespace dsgx::app
