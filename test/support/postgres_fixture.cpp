// The shared PostgreSQL server of a ctest run (test/CMakeLists: the `postgres` fixture):
//   postgres_fixture start DIR   initdb and start a server in DIR, write its URI to DIR/uri
//   postgres_fixture stop DIR    stop it and delete DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "postgres_server.h"

int main(int argc, char** argv) {
  using namespace shapeprint::fixtures;
  if (argc != 3) {
    std::fprintf(stderr, "usage: postgres_fixture start|stop DIR\n");
    return 2;
  }
  const std::string action = argv[1], dir = argv[2];
  // Who runs the server is decided by start_server; stop repeats the decision.
  std::string run_as;
  try {
    if (action == "start") {
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      int port = 0;
      start_server(dir, run_as, port);
      std::ofstream(dir + "/uri") << server_uri(port) << "\n";
      std::ofstream(dir + "/run_as") << run_as;
      std::printf("PostgreSQL test server at %s\n", server_uri(port).c_str());
      return 0;
    }
    if (action == "stop") {
      std::ifstream in(dir + "/run_as");
      std::getline(in, run_as);
      stop_server(dir, run_as);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "postgres_fixture: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "postgres_fixture: unknown action %s\n", action.c_str());
  return 2;
}
