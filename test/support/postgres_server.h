// A throwaway PostgreSQL server for the store tests: initdb into a temporary folder, started on
// a loopback port (as the `postgres` user when the tests run as root), stopped and deleted when
// the test process ends. Under ctest one server serves every test (postgres_fixture, named by
// $SHAPEPRINT_TEST_POSTGRES_DIR). Needs Debian's postgresql package (scripts/install-deps.sh).
#pragma once

#include <string>

namespace shapeprint::fixtures {

/// initdb into `dir` and start a server there on a free loopback port (`port`); `run_as` is set
/// to the prefix that runs commands as the postgres user when needed. Throws std::runtime_error.
void start_server(const std::string& dir, std::string& run_as, int& port);
/// The same in a new folder under /tmp, which it returns.
std::string start_server_in_new_folder(std::string& run_as, int& port);
/// Stops the server in `dir` at once (as a crash or power cut would), keeping its data.
void halt_server(const std::string& dir, const std::string& run_as);
/// Starts the halted server of `dir` again on `port`.
void restart_server(const std::string& dir, const std::string& run_as, int port);
/// Stops the server in `dir` and deletes the folder.
void stop_server(const std::string& dir, const std::string& run_as);
/// "postgresql://postgres@127.0.0.1:PORT/": append a database name.
std::string server_uri(int port);

class PostgresServer {
 public:
  /// The process's server, started on first use. Throws std::runtime_error saying why it could
  /// not start.
  static PostgresServer& instance();
  ~PostgresServer();

  /// A new, empty database on the server; returns its connection URI.
  std::string create_database();

 private:
  PostgresServer();
  std::string dir_, run_as_;  // empty dir_: a shared server this process does not own
  std::string base_uri_;
  int port_ = 0;
  int databases_ = 0;
};

}  // namespace shapeprint::fixtures
