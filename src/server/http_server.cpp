#include "shapeprint/server/http_server.h"

#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "shapeprint/util/error.h"

namespace fs = std::filesystem;

namespace shapeprint {
namespace {

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200) {
  res.status = status;
  // Messages may quote a client's bytes (a file name), which need not be UTF-8.
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, {{"error", message}}, status);
}

/// The HTTP status that fits one of the library's errors.
int status_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Resource:
      return 413;
    case ErrorKind::Store:
      return 503;  // locked, or the server unreachable: worth retrying
    default:
      return 400;
  }
}

/// Runs `handler`, answering what it throws as {"error": "..."} with a fitting status.
Handler guarded(Handler handler) {
  return [handler](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const ServiceError& e) {
      send_error(res, e.status(), e.what());
    } catch (const Error& e) {
      send_error(res, status_for(e.kind()), e.what());
    } catch (const std::invalid_argument& e) {
      send_error(res, 400, e.what());
    } catch (const std::bad_alloc&) {
      send_error(res, 413, "the request needs more memory than the server has");
    } catch (const std::exception& e) {
      send_error(res, 500, e.what());
    }
  };
}

/// A form field (multipart or URL-encoded) or query parameter; `fallback` when absent.
std::string field(const httplib::Request& req, const std::string& key,
                  const std::string& fallback = "") {
  if (req.has_file(key)) return req.get_file_value(key).content;
  if (req.has_param(key)) return req.get_param_value(key);
  return fallback;
}

double number_field(const httplib::Request& req, const std::string& key, double fallback, double lo,
                    double hi) {
  const std::string text = field(req, key);
  if (text.empty()) return fallback;
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value >= lo && value <= hi))
    throw std::invalid_argument("'" + key + "' must be a number from " + std::to_string(lo) +
                                " to " + std::to_string(hi) + ", not '" + text + "'");
  return value;
}

/// The shape a request names in `key`: a file part (with a file name) is an upload, a plain
/// field a stored name.
ShapeRef shape_field(const httplib::Request& req, const std::string& key) {
  ShapeRef ref;
  if (req.has_file(key) && !req.get_file_value(key).filename.empty()) {
    const httplib::MultipartFormData& f = req.get_file_value(key);
    ref.upload = Upload{f.filename, f.content};
  } else {
    ref.name = field(req, key);
  }
  if (!ref.upload && ref.name.empty())
    throw std::invalid_argument("give '" + key + "': a file to upload or a stored shape's name");
  return ref;
}

/// Whether `given` equals `expected`, in time independent of where they differ.
bool same_token(const std::string& given, const std::string& expected) {
  if (expected.empty()) return false;
  unsigned char difference = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i)
    difference |= static_cast<unsigned char>(given[i] ^ expected[i % expected.size()]);
  return difference == 0;
}

}  // namespace

std::string installed_web_root(const std::string& executable) {
  std::error_code error;
  const fs::path folder = fs::weakly_canonical(fs::path(executable), error).parent_path();
  for (const fs::path& candidate :
       {folder / ".." / "share" / "shapeprint" / "web", folder / "share" / "shapeprint" / "web"})
    if (fs::is_regular_file(candidate / "index.html", error))
      return fs::weakly_canonical(candidate, error).string();
  return "";
}

struct HttpServer::Impl {
  ShapeService& service;
  ServeOptions options;
  httplib::Server server;
  int port = 0;

  Impl(ShapeService& s, ServeOptions o) : service(s), options(std::move(o)) {}

  /// Throws ServiceError unless the request carries the write token.
  void require_writer(const httplib::Request& req) const {
    if (options.write_token.empty())
      throw ServiceError(403, "this server takes no changes: start it with --write-token");
    const std::string header = req.get_header_value("Authorization");
    const std::string prefix = "Bearer ";
    if (header.rfind(prefix, 0) != 0)
      throw ServiceError(401, "changes need the header 'Authorization: Bearer TOKEN'");
    if (!same_token(header.substr(prefix.size()), options.write_token))
      throw ServiceError(403, "the token is not this server's write token");
  }

  void routes() {
    server.Get("/api/shapes", guarded([this](const httplib::Request& req, httplib::Response& res) {
                 const double offset = number_field(req, "offset", 0, 0, 1e15);
                 const double limit = number_field(req, "limit", 0, 0, 1e15);
                 send_json(res, service.shapes(static_cast<std::size_t>(offset),
                                               static_cast<std::size_t>(limit)));
               }));
    server.Get(R"(/api/shapes/([^/]+)/thumbnail\.png)",
               guarded([this](const httplib::Request& req, httplib::Response& res) {
                 const int size = static_cast<int>(number_field(req, "size", 240, 16, 1024));
                 res.set_content(service.thumbnail(req.matches[1], size), "image/png");
                 res.set_header("Cache-Control", "no-cache");
               }));
    server.Get(R"(/api/shapes/([^/]+)/surface)",
               guarded([this](const httplib::Request& req, httplib::Response& res) {
                 send_json(res, service.surface(req.matches[1]));
               }));
    server.Get(R"(/api/shapes/([^/]+))",
               guarded([this](const httplib::Request& req, httplib::Response& res) {
                 send_json(res, service.shape(req.matches[1]));
               }));
    server.Post("/api/query", guarded([this](const httplib::Request& req, httplib::Response& res) {
                  SearchOptions search;
                  search.top = static_cast<std::size_t>(number_field(req, "top", 10, 1, 1000));
                  search.min_resemblance = number_field(req, "min", 0, 0, 1);
                  const ShapeRef query = req.has_file("file") || !field(req, "file").empty()
                                             ? shape_field(req, "file")
                                             : shape_field(req, "name");
                  send_json(res, service.query(query, search));
                }));
    server.Post("/api/overlap",
                guarded([this](const httplib::Request& req, httplib::Response& res) {
                  send_json(res, service.overlap(shape_field(req, "a"), shape_field(req, "b")));
                }));
    server.Get("/api/duplicates",
               guarded([this](const httplib::Request& req, httplib::Response& res) {
                 send_json(res, service.duplicates(number_field(req, "min", 0.05, 1e-3, 1)));
               }));
    server.Get("/api/map", guarded([this](const httplib::Request&, httplib::Response& res) {
                 send_json(res, service.map());
               }));
    server.Post("/api/shapes", guarded([this](const httplib::Request& req, httplib::Response& res) {
                  require_writer(req);
                  const ShapeRef ref = shape_field(req, "file");
                  if (!ref.upload) throw std::invalid_argument("'file' must be an uploaded file");
                  send_json(res, service.add(*ref.upload, field(req, "label")), 201);
                }));
    server.Delete(R"(/api/shapes/([^/]+))",
                  guarded([this](const httplib::Request& req, httplib::Response& res) {
                    require_writer(req);
                    service.remove(req.matches[1]);
                    send_json(res, {{"removed", std::string(req.matches[1])}});
                  }));
  }

  void limits() {
    const int threads = options.threads;
    server.new_task_queue = [threads] {
      return new httplib::ThreadPool(static_cast<std::size_t>(threads));
    };
    server.set_payload_max_length(options.max_upload_mb << 20);
    server.set_read_timeout(options.io_timeout_seconds, 0);
    server.set_write_timeout(options.io_timeout_seconds, 0);
    server.set_keep_alive_timeout(5);
    // The page loads only its own files; nothing may frame it or guess content types.
    server.set_default_headers(
        {{"X-Content-Type-Options", "nosniff"},
         {"Content-Security-Policy",
          "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
          "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"},
         {"X-Frame-Options", "DENY"},
         {"Referrer-Policy", "no-referrer"}});
    const std::size_t max_mb = options.max_upload_mb;
    server.set_error_handler([max_mb](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return;
      switch (res.status) {
        case 413:
          send_error(res, 413,
                     "the request is larger than the server takes (" + std::to_string(max_mb) +
                         " MB; serve --max-upload-mb)");
          break;
        case 404:
          send_error(res, 404, "nothing at " + req.path);
          break;
        case 400:
          send_error(res, 400, "a malformed request (its headers or multipart body)");
          break;
        default:
          send_error(res, res.status,
                     "the request was refused (HTTP " + std::to_string(res.status) + ")");
      }
    });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
          send_error(res, 500, "the server failed on this request");
        });
    if (options.log_requests)
      server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
        std::fprintf(stderr, "%s %s %d\n", req.method.c_str(), req.path.c_str(), res.status);
      });
  }
};

HttpServer::HttpServer(ShapeService& service, ServeOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {
  const ServeOptions& o = impl_->options;
  if (o.port < 0 || o.port > 65535) throw std::invalid_argument("the port must be 0 to 65535");
  if (o.threads < 1) throw std::invalid_argument("serve needs at least one thread");
  if (o.max_upload_mb < 1) throw std::invalid_argument("--max-upload-mb must be at least 1");
  impl_->limits();
  impl_->routes();
  if (!o.web_root.empty() && !impl_->server.set_mount_point("/", o.web_root))
    throw InputError(o.web_root, "not a folder the page can be served from");
}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  const ServeOptions& o = impl_->options;
  const std::string address = o.host + ":" + std::to_string(o.port);
  impl_->port = o.port == 0 ? impl_->server.bind_to_any_port(o.host)
                            : (impl_->server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (impl_->port < 0)
    throw InputError(address, "cannot listen there (in use, or not an address of this machine)");
  return impl_->port;
}

void HttpServer::listen() { impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace shapeprint
