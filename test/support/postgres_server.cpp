#include "postgres_server.h"

#include <libpq-fe.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace shapeprint::fixtures {
namespace {

int shell(const std::string& command) { return std::system(command.c_str()); }

std::string server_bindir() {
  FILE* p = popen("pg_config --bindir 2>/dev/null", "r");
  std::string out;
  if (p) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (out.empty() || !std::filesystem::exists(out + "/initdb"))
    throw std::runtime_error("PostgreSQL server binaries not found (install Debian's postgresql)");
  return out;
}

/// Starts the server of `dir` on `port`, waiting until it accepts connections.
bool pg_ctl_start(const std::string& bin, const std::string& dir, const std::string& run_as,
                  int port) {
  return shell(run_as + bin + "/pg_ctl -D " + dir + "/data -l " + dir + "/server.log -w -o \"-p " +
               std::to_string(port) + " -k " + dir +
               " -c listen_addresses=127.0.0.1 -c fsync=off\" start > /dev/null 2>&1") == 0;
}

std::string uri_of(int port) {
  return "postgresql://postgres@127.0.0.1:" + std::to_string(port) + "/";
}

}  // namespace

std::string start_server_in_new_folder(std::string& run_as, int& port) {
  char pattern[] = "/tmp/shapeprint_pg_XXXXXX";
  if (!mkdtemp(pattern)) throw std::runtime_error("cannot make a folder for the test server");
  const std::string dir = pattern;
  start_server(dir, run_as, port);
  return dir;
}

void start_server(const std::string& dir, std::string& run_as, int& port) {
  const std::string bin = server_bindir();
  run_as.clear();
  if (geteuid() == 0) {
    // PostgreSQL refuses to run as root.
    const passwd* pw = getpwnam("postgres");
    if (!pw) throw std::runtime_error("running as root but there is no 'postgres' user");
    if (chown(dir.c_str(), pw->pw_uid, pw->pw_gid) != 0)
      throw std::runtime_error("cannot hand " + dir + " to the postgres user");
    run_as = "runuser -u postgres -- ";
  }
  if (shell(run_as + bin + "/initdb -D " + dir + "/data -A trust -U postgres --no-sync > " + dir +
            "/initdb.log 2>&1") != 0)
    throw std::runtime_error("initdb failed (see " + dir + "/initdb.log)");
  port = 0;
  for (int attempt = 0; attempt < 8 && port == 0; ++attempt) {
    const int candidate = 20000 + (getpid() * 7 + attempt * 131) % 30000;
    if (pg_ctl_start(bin, dir, run_as, candidate)) port = candidate;
  }
  if (port == 0) throw std::runtime_error("cannot start PostgreSQL (see " + dir + "/server.log)");
}

void halt_server(const std::string& dir, const std::string& run_as) {
  shell(run_as + server_bindir() + "/pg_ctl -D " + dir +
        "/data -m immediate stop > /dev/null 2>&1");
}

void restart_server(const std::string& dir, const std::string& run_as, int port) {
  if (!pg_ctl_start(server_bindir(), dir, run_as, port))
    throw std::runtime_error("cannot restart PostgreSQL (see " + dir + "/server.log)");
}

void stop_server(const std::string& dir, const std::string& run_as) {
  halt_server(dir, run_as);
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
}

std::string server_uri(int port) { return uri_of(port); }

PostgresServer& PostgresServer::instance() {
  static PostgresServer server;
  return server;
}

PostgresServer::PostgresServer() {
  if (const char* shared = std::getenv("SHAPEPRINT_TEST_POSTGRES_DIR")) {
    // A server started once for the whole ctest run (the postgres fixture of test/CMakeLists).
    std::ifstream in(std::string(shared) + "/uri");
    if (!(in >> base_uri_))
      throw std::runtime_error(std::string("no shared test server in ") + shared);
    return;
  }
  dir_ = start_server_in_new_folder(run_as_, port_);
  base_uri_ = uri_of(port_);
}

PostgresServer::~PostgresServer() {
  if (!dir_.empty()) stop_server(dir_, run_as_);
}

std::string PostgresServer::create_database() {
  const std::string& base = base_uri_;
  // Named by process too: test processes share one server under ctest.
  const std::string name =
      "store_test_" + std::to_string(getpid()) + "_" + std::to_string(++databases_);
  PGconn* c = PQconnectdb((base + "postgres").c_str());
  if (PQstatus(c) != CONNECTION_OK) {
    const std::string what = PQerrorMessage(c);
    PQfinish(c);
    throw std::runtime_error("cannot connect to the test server: " + what);
  }
  PGresult* r = PQexec(c, ("CREATE DATABASE " + name).c_str());
  const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK;
  const std::string what = PQresultErrorMessage(r);
  PQclear(r);
  PQfinish(c);
  if (!ok) throw std::runtime_error("cannot create a test database: " + what);
  return base + name;
}

}  // namespace shapeprint::fixtures
