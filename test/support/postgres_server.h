// A throwaway PostgreSQL server for the store tests: initdb into a temporary folder, started on
// a loopback port (as the `postgres` user when the tests run as root), stopped and deleted when
// the test process ends. Needs Debian's postgresql package (scripts/install-deps.sh).
#pragma once

#include <string>

namespace shapeprint::fixtures {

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
  std::string dir_, bin_, run_as_;
  int port_ = 0;
  int databases_ = 0;
};

}  // namespace shapeprint::fixtures
