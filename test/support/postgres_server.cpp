#include "postgres_server.h"

#include <libpq-fe.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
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

}  // namespace

PostgresServer& PostgresServer::instance() {
  static PostgresServer server;
  return server;
}

PostgresServer::PostgresServer() : bin_(server_bindir()) {
  char pattern[] = "/tmp/shapeprint_pg_XXXXXX";
  if (!mkdtemp(pattern)) throw std::runtime_error("cannot make a folder for the test server");
  dir_ = pattern;
  if (geteuid() == 0) {
    // PostgreSQL refuses to run as root.
    const passwd* pw = getpwnam("postgres");
    if (!pw) throw std::runtime_error("running as root but there is no 'postgres' user");
    if (chown(dir_.c_str(), pw->pw_uid, pw->pw_gid) != 0)
      throw std::runtime_error("cannot hand " + dir_ + " to the postgres user");
    run_as_ = "runuser -u postgres -- ";
  }
  if (shell(run_as_ + bin_ + "/initdb -D " + dir_ + "/data -A trust -U postgres --no-sync > " +
            dir_ + "/initdb.log 2>&1") != 0)
    throw std::runtime_error("initdb failed (see " + dir_ + "/initdb.log)");
  for (int attempt = 0; attempt < 8 && port_ == 0; ++attempt) {
    const int port = 20000 + (getpid() * 7 + attempt * 131) % 30000;
    if (shell(run_as_ + bin_ + "/pg_ctl -D " + dir_ + "/data -l " + dir_ +
              "/server.log -w -o \"-p " + std::to_string(port) + " -k " + dir_ +
              " -c listen_addresses=127.0.0.1 -c fsync=off\" start > /dev/null 2>&1") == 0)
      port_ = port;
  }
  if (port_ == 0) throw std::runtime_error("cannot start PostgreSQL (see " + dir_ + "/server.log)");
}

PostgresServer::~PostgresServer() {
  if (port_ != 0)
    shell(run_as_ + bin_ + "/pg_ctl -D " + dir_ + "/data -m immediate stop > /dev/null 2>&1");
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string PostgresServer::create_database() {
  const std::string base = "postgresql://postgres@127.0.0.1:" + std::to_string(port_) + "/";
  const std::string name = "store_test_" + std::to_string(++databases_);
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
