// `shapeprint serve` under load (issue 32, part 5): a store of the shared SHREC meshes served in
// process on loopback; 1, 4 and 16 clients each run a bounded loop of queries — uploads of a
// mesh, and stored names — and the table gives median and p99 latency, errors (any answer but
// 200), lost requests (no answer at all) and the server's memory before and after. The peer, in
// the same run: the same upload queries as `shapeprint db query` calls, each opening the store
// afresh (what a service had to do before serve).
//
//   build/bench/serve_load [--requests 12] [--cli build/shapeprint]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "shapeprint/applications/shape_store.h"
#include "shapeprint/server/http_server.h"
#include "test_support.h"

// After Eigen: cpp-httplib's headers (through OpenSSL's) leave macros Eigen's templates trip on.
#include <httplib.h>

using namespace shapeprint;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double resident_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  return 0;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct Round {
  std::vector<double> latencies_ms;
  int errors = 0, lost = 0;
  double wall = 0;
};

/// `clients` threads, each sending `requests` queries made by `form(client, i)`.
Round run_round(int port, int clients, int requests,
                const std::function<httplib::MultipartFormDataItems(int, int)>& form) {
  Round round;
  std::mutex mutex;
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> threads;
  for (int k = 0; k < clients; ++k)
    threads.emplace_back([&, k] {
      httplib::Client client("127.0.0.1", port);
      client.set_read_timeout(300, 0);
      for (int i = 0; i < requests; ++i) {
        const Clock::time_point sent = Clock::now();
        const auto answer = client.Post("/api/query", form(k, i));
        const double ms = 1000 * seconds_since(sent);
        const std::lock_guard<std::mutex> lock(mutex);
        if (!answer) {
          ++round.lost;
          continue;
        }
        if (answer->status != 200) ++round.errors;
        round.latencies_ms.push_back(ms);
      }
    });
  for (std::thread& t : threads) t.join();
  round.wall = seconds_since(start);
  return round;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"serve under load: 1, 4 and 16 clients querying by upload and by stored name"};
  int requests = 12;
  std::string cli = (fs::path(argv[0]).parent_path().parent_path() / "shapeprint").string();
  app.add_option("--requests", requests, "queries per client and kind")->capture_default_str();
  app.add_option("--cli", cli, "the shapeprint program, for the db query peer")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const std::string meshes = fixtures::data_dir() + "/retrieval/shrec07_watertight";
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(meshes))
    if (entry.path().extension() == ".off") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    std::fprintf(stderr, "serve_load: no meshes in %s (set SHAPEPRINT_DATA)\n", meshes.c_str());
    return 1;
  }
  fixtures::ScratchDir scratch("shapeprint-serve-load");
  const std::string store_path = (scratch.path() / "collection.db").string();
  {
    StoreRequest request;
    request.normalization = Normalization::Diagonal;
    auto store = create_store(store_path, make_store_header(request));
    add_to_store(*store, paths, {});
  }
  std::vector<std::string> contents, names;
  for (const std::string& p : paths) {
    contents.push_back(fixtures::file_bytes(p));
    names.push_back(fs::path(p).stem().string());
  }
  // Each client starts at its own place in the list, so that uploads differ between clients.
  const auto pick = [&](int client, int i) {
    return static_cast<std::size_t>(client * 7 + i * 3) % paths.size();
  };
  const auto upload = [&](int client, int i) {
    const std::size_t k = pick(client, i);
    return httplib::MultipartFormDataItems{
        {"file", contents[k], names[k] + ".off", "application/octet-stream"}};
  };
  const auto by_name = [&](int client, int i) {
    return httplib::MultipartFormDataItems{{"name", names[pick(client, i)], "", ""}};
  };

  const double before_open = resident_mb();
  ShapeService service(open_store(store_path));
  ServeOptions options;
  options.port = 0;
  options.log_requests = false;
  HttpServer server(service, options);
  const int port = server.bind();
  std::thread listener([&] { server.listen(); });
  const double before = resident_mb();

  std::printf(
      "# serve under load: %zu SHREC meshes stored, %d queries per client and kind,\n"
      "# %d server threads, %zu uploads fingerprinted at once\n",
      paths.size(), requests, options.threads, ServiceOptions{}.max_concurrent_uploads);
  double one_client_upload_ms = 0;
  std::printf("| clients | query | requests | median ms | p99 ms | errors | lost | queries/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (int clients : {1, 4, 16})
    for (const auto& [kind, form] : {std::pair{"upload", std::function(upload)},
                                     std::pair{"stored name", std::function(by_name)}}) {
      const Round r = run_round(port, clients, requests, form);
      if (clients == 1 && std::string(kind) == "upload")
        one_client_upload_ms = quantile(r.latencies_ms, 0.5);
      std::printf("| %d | %s | %d | %.1f | %.1f | %d | %d | %.1f |\n", clients, kind,
                  clients * requests, quantile(r.latencies_ms, 0.5), quantile(r.latencies_ms, 0.99),
                  r.errors, r.lost, static_cast<double>(r.latencies_ms.size()) / r.wall);
      std::fflush(stdout);
    }
  const double after = resident_mb();
  server.stop();
  listener.join();
  std::printf(
      "\nserver memory (resident, whole process): %.0f MB before the store was opened, "
      "%.0f MB serving before the first request, %.0f MB after the last\n",
      before_open, before, after);

  // The peer: one `db query` process per upload query, one client at a time.
  std::vector<double> peer_ms;
  for (int i = 0; i < requests; ++i) {
    const std::size_t k = pick(0, i);
    const Clock::time_point start = Clock::now();
    const fixtures::CliRun run =
        fixtures::run_cli(cli, "db query " + store_path + " " + paths[k] + " --json");
    peer_ms.push_back(1000 * seconds_since(start));
    if (run.status != 0) {
      std::fprintf(stderr, "serve_load: %s db query failed: %s\n", cli.c_str(), run.err.c_str());
      return 1;
    }
  }
  const double peer = quantile(peer_ms, 0.5);
  std::printf(
      "\npeer, same run: `shapeprint db query` per upload query, 1 client: median %.1f ms "
      "(%d calls); serve's median for the same queries %.1f ms, %.2fx the peer's\n",
      peer, requests, one_client_upload_ms, one_client_upload_ms / peer);
  return 0;
}
