// shapeprint serve STORE: search a store from a browser or with curl — the JSON API of
// docs/http.md and the web page, the store opened once.
#include <signal.h>

#include <cstdio>
#include <thread>

#include "commands.h"
#include "shapeprint/server/http_server.h"
#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint::cli {
namespace {

struct ServeCommand {
  std::string location;
  ServeOptions serve;
  std::size_t max_concurrent_uploads = 2;
};

void run(const ServeCommand& c) {
  ServeOptions options = c.serve;
  if (options.web_root.empty()) {
    options.web_root = installed_web_root("/proc/self/exe");
    if (options.web_root.empty())
      std::fprintf(stderr,
                   "shapeprint: warning: no web page installed beside the program; "
                   "serving the API only (--web-root DIR names one)\n");
  }
  // SIGINT and SIGTERM are taken by a thread of their own (sigwait), which stops the server:
  // every thread started from here on inherits the blocked mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  ServiceOptions service_options;
  service_options.max_concurrent_uploads = c.max_concurrent_uploads;
  ShapeService service(open_store(c.location), service_options);
  HttpServer server(service, options);
  const int port = server.bind();
  const std::size_t shapes = service.shapes(0, 1)["total"].get<std::size_t>();
  std::printf("serving %s (%zu shapes) at http://%s:%d/\n", c.location.c_str(), shapes,
              options.host.c_str(), port);
  std::fflush(stdout);
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    server.stop();
  });
  server.listen();
  // listen() also returns when the server fails; wake the watcher then.
  pthread_kill(watcher.native_handle(), SIGTERM);
  watcher.join();
}

}  // namespace

void register_serve_command(CLI::App& app) {
  auto c = std::make_shared<ServeCommand>();
  CLI::App* sub = app.add_subcommand(
      "serve", "search a store from a browser: a JSON API (docs/http.md) and a web page");
  sub->add_option("db", c->location,
                  "database: an SQLite file, or a PostgreSQL URI (postgresql://...) or DSN")
      ->required();
  sub->add_option("--host", c->serve.host, "address to listen on (loopback unless you say)")
      ->capture_default_str();
  sub->add_option("--port", c->serve.port, "port (0: any free one)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  sub->add_option("--max-upload-mb", c->serve.max_upload_mb,
                  "larger request bodies are refused (413)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 20));
  sub->add_option("--write-token", c->serve.write_token,
                  "allow POST /api/shapes and DELETE /api/shapes/NAME with 'Authorization: Bearer "
                  "TOKEN' (without it the store is never changed)");
  sub->add_option("--threads", c->serve.threads, "requests handled at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  sub->add_option("--max-uploads", c->max_concurrent_uploads,
                  "uploads fingerprinted at once; more wait up to 30 s for a turn, then 503 (busy)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  sub->add_option("--timeout", c->serve.io_timeout_seconds,
                  "seconds a request may stall while sending or receiving")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  sub->add_option("--web-root", c->serve.web_root,
                  "folder of the web page (default: the one installed with the program)")
      ->check(CLI::ExistingDirectory);
  sub->add_flag(
      "--quiet", [c](std::int64_t) { c->serve.log_requests = false; },
      "no line per request on stderr");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
