// `shapeprint serve`: the shape service over HTTP (cpp-httplib, threaded) — a JSON API under
// /api/ (docs/http.md) and the web page's files at /.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "shapeprint/server/shape_service.h"

namespace shapeprint {

struct ServeOptions {
  std::string host = "127.0.0.1";   ///< loopback unless asked otherwise
  int port = 8080;                  ///< 0: any free port (bind() says which)
  std::size_t max_upload_mb = 200;  ///< larger request bodies are refused with 413
  /// Bearer token that POST /api/shapes and DELETE /api/shapes/{name} must carry; empty: both
  /// are refused (403).
  std::string write_token;
  int threads = 8;  ///< requests handled at once
  /// A request whose body or answer does not move for this long is dropped.
  int io_timeout_seconds = 30;
  std::string web_root;      ///< the page's files (index.html, ...); empty: the API only
  bool log_requests = true;  ///< a line per request on stderr
};

/// The folder of the web page installed with the program: share/shapeprint/web beside or above
/// the folder of `executable`; empty when there is none.
std::string installed_web_root(const std::string& executable);

class HttpServer {
 public:
  /// `service` must outlive the server. Throws std::invalid_argument for options out of range.
  HttpServer(ShapeService& service, ServeOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds the address; returns the port. Throws InputError naming the address when it cannot.
  int bind();
  /// Serves until stop() (from another thread); bind() first.
  void listen();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shapeprint
