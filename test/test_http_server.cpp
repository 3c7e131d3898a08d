// server/: the JSON API of `shapeprint serve` over real HTTP on loopback, against a store of
// shared meshes and a planted moved copy.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "scratch.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/shape_store.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/server/http_server.h"
#include "test_support.h"

// After Eigen: cpp-httplib's headers (through OpenSSL's) leave macros Eigen's templates trip on.
#include <httplib.h>

using namespace shapeprint;
using nlohmann::json;

namespace {

const std::vector<std::string> kMeshes = {"ant_081",  "ant_083",  "airplane_061", "airplane_072",
                                          "fish_224", "hand_185", "teddy_162",    "octopus_121"};

/// A store of kMeshes and ant_081_moved (ant_081 turned and moved, re-saved as PLY), served on a
/// free loopback port for as long as it lives.
class RunningServer {
 public:
  RunningServer(const std::string& mesh_dir, ServeOptions options = {},
                ServiceOptions service_options = {}) {
    static int made = 0;  // a test may run several servers
    const std::filesystem::path dir = fixtures::scratch_dir() / std::to_string(++made);
    std::filesystem::create_directories(dir);
    store_path = (dir / "served.db").string();
    StoreRequest request;
    request.normalization = Normalization::Diagonal;
    auto store = create_store(store_path, make_store_header(request));
    std::vector<std::string> paths;
    for (const std::string& name : kMeshes) paths.push_back(mesh_dir + "/" + name + ".off");
    moved_path = (dir / "ant_081_moved.ply").string();
    write_surface(
        fixtures::mapped(read_surface(paths[0]), fixtures::random_rigid_motion(7, 2.0).matrix()),
        moved_path);
    paths.push_back(moved_path);
    add_to_store(*store, paths, {});
    service = std::make_unique<ShapeService>(std::move(store), service_options);
    options.port = 0;
    options.log_requests = false;
    server = std::make_unique<HttpServer>(*service, options);
    port = server->bind();
    thread = std::thread([this] { server->listen(); });
  }
  ~RunningServer() {
    server->stop();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(60, 0);
    return c;
  }

  std::string store_path, moved_path;
  std::unique_ptr<ShapeService> service;
  std::unique_ptr<HttpServer> server;
  int port = 0;
  std::thread thread;
};

httplib::MultipartFormData file_part(const std::string& field, const std::string& path) {
  return {field, fixtures::file_bytes(path), std::filesystem::path(path).filename().string(),
          "application/octet-stream"};
}

json body_of(const httplib::Result& r) { return json::parse(r->body); }

}  // namespace

#define SHAPEPRINT_REQUIRE_MESHES(var)                                              \
  SHAPEPRINT_REQUIRE_DATA(var##_probe, "retrieval/shrec07_watertight/ant_081.off"); \
  const std::string var = std::filesystem::path(var##_probe).parent_path().string()

TEST(HttpServer, ListsEveryStoredShapeAndPagesThrough) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  RunningServer s(meshes);
  auto c = s.client();
  const auto all = c.Get("/api/shapes");
  ASSERT_TRUE(all);
  ASSERT_EQ(all->status, 200);
  const json list = body_of(all);
  EXPECT_EQ(list["total"], kMeshes.size() + 1);
  ASSERT_EQ(list["shapes"].size(), kMeshes.size() + 1);
  const json page = body_of(c.Get("/api/shapes?offset=2&limit=3"));
  ASSERT_EQ(page["shapes"].size(), 3u);
  EXPECT_EQ(page["shapes"][0]["name"], list["shapes"][2]["name"]);
  EXPECT_EQ(page["shapes"][2]["name"], list["shapes"][4]["name"]);
  const json detail = body_of(c.Get("/api/shapes/ant_081"));
  EXPECT_EQ(detail["entries"]["count"], 1000);
  EXPECT_EQ(detail["entries"]["form"], "compact");
  EXPECT_EQ(c.Get("/api/shapes?limit=ten")->status, 400);
}

TEST(HttpServer, AnUploadFindsItselfFirstAsDbQueryDoesWithItsVerifiedPose) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  RunningServer s(meshes);
  auto c = s.client();
  const auto r = c.Post(
      "/api/query", httplib::MultipartFormDataItems{file_part("file", meshes + "/airplane_061.off"),
                                                    {"top", "4", "", ""}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json answer = body_of(r);
  ASSERT_EQ(answer["results"].size(), 4u);
  EXPECT_EQ(answer["results"][0]["name"], "airplane_061");
  EXPECT_DOUBLE_EQ(answer["results"][0]["verified"], 1.0);
  EXPECT_GT(answer["query"]["points"].size(), 3000u);
  // The same list as search_store (what `db query` prints) for the same file.
  auto store = open_store(s.store_path);
  const StoreSearch direct =
      search_store(*store, fingerprint_for_store(meshes + "/airplane_061.off", *store), {4});
  for (std::size_t i = 0; i < direct.hits.size(); ++i) {
    EXPECT_EQ(answer["results"][i]["name"], direct.hits[i].record.name);
    EXPECT_DOUBLE_EQ(answer["results"][i]["resemblance"], direct.hits[i].resemblance);
  }
  // A result whose motion too little of the shapes verifies carries none (a picture of a twin
  // pose, or of an identity, would read as an answer); the others carry theirs.
  int unverified = 0;
  for (const json& r : answer["results"]) {
    const bool trusted = r["verified"].get<double>() >= kTrustedMotionOverlap;
    unverified += !trusted;
    EXPECT_EQ(r["transform"].is_null(), !trusted) << r["name"];
  }
  EXPECT_GT(unverified, 0);
  // The moved copy's verified motion carries ant_081's matched centres onto the copy's.
  const json moved = body_of(
      c.Post("/api/query", httplib::MultipartFormDataItems{{"name", "ant_081_moved", "", ""}}));
  const json& hit =
      moved["results"][1]["name"] == "ant_081" ? moved["results"][1] : moved["results"][0];
  ASSERT_EQ(hit["name"], "ant_081");
  EXPECT_GT(hit["verified"].get<double>(), 0.9);
  const Eigen::Matrix3d rotation = [&] {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m(i, j) = hit["transform"][i][j];
    return m;
  }();
  const Eigen::Matrix3d truth = fixtures::random_rigid_motion(7, 2.0).rotation().transpose();
  EXPECT_LT(fixtures::rotation_degrees(rotation * truth.transpose()), 2.0);
}

TEST(HttpServer, AStoredNameQueriesAsItsUploadDoes) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  RunningServer s(meshes);
  auto c = s.client();
  const json by_name =
      body_of(c.Post("/api/query", httplib::MultipartFormDataItems{{"name", "fish_224", "", ""}}));
  const json by_upload = body_of(c.Post(
      "/api/query", httplib::MultipartFormDataItems{file_part("file", meshes + "/fish_224.off")}));
  ASSERT_EQ(by_name["results"].size(), by_upload["results"].size());
  for (std::size_t i = 0; i < by_name["results"].size(); ++i) {
    EXPECT_EQ(by_name["results"][i]["name"], by_upload["results"][i]["name"]);
    EXPECT_EQ(by_name["results"][i]["matches"], by_upload["results"][i]["matches"]);
  }
}

TEST(HttpServer, OverlapMapDuplicatesAndPicturesOfTheStore) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  RunningServer s(meshes);
  auto c = s.client();
  const json overlap =
      body_of(c.Post("/api/overlap", httplib::MultipartFormDataItems{
                                         {"a", "ant_081", "", ""}, file_part("b", s.moved_path)}));
  EXPECT_GT(overlap["verified"].get<double>(), 0.9);
  EXPECT_EQ(overlap["b"], "ant_081_moved");
  const json map = body_of(c.Get("/api/map"));
  EXPECT_EQ(map["shapes"].size(), kMeshes.size() + 1);
  const json duplicates = body_of(c.Get("/api/duplicates?min=0.3"));
  ASSERT_EQ(duplicates["pairs"].size(), 1u) << duplicates.dump();
  EXPECT_EQ(duplicates["pairs"][0]["relation"], "copy");
  const auto png = c.Get("/api/shapes/ant_081/thumbnail.png?size=100");
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
  const json surface = body_of(c.Get("/api/shapes/ant_081/surface"));
  EXPECT_EQ(surface["from"], "mesh");
  EXPECT_EQ(surface["points"].size() % 3, 0u);
  EXPECT_GT(surface["points"].size(), 3000u);
}

TEST(HttpServer, ABadUploadIsRefusedNamingTheFileAndChangesNothing) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  ServeOptions options;
  options.write_token = "t0ken";
  RunningServer s(meshes, options);
  auto c = s.client();
  const httplib::Headers auth = {{"Authorization", "Bearer t0ken"}};
  const std::string before = fixtures::file_bytes(s.store_path);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n"},
      {"empty.off", ""},
      {"notes.txt", "hello"},
      {"../../etc/passwd.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"}};
  for (const auto& [name, content] : bad) {
    const auto r =
        c.Post("/api/shapes", auth, httplib::MultipartFormDataItems{{"file", content, name, ""}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << name << ": " << r->body;
    const std::string message = body_of(r)["error"];
    EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find("shapeprint-serve"), std::string::npos) << message;
  }
  EXPECT_EQ(body_of(c.Get("/api/shapes"))["total"], kMeshes.size() + 1);
  EXPECT_EQ(fixtures::file_bytes(s.store_path), before);
}

TEST(HttpServer, ChangesNeedTheWriteToken) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  const auto upload = httplib::MultipartFormDataItems{file_part("file", meshes + "/teddy_162.off"),
                                                      {"label", "bear", "", ""}};
  {
    RunningServer read_only(meshes);
    auto c = read_only.client();
    EXPECT_EQ(c.Post("/api/shapes", {{"Authorization", "Bearer x"}}, upload)->status, 403);
    EXPECT_EQ(c.Delete("/api/shapes/ant_081")->status, 403);
  }
  ServeOptions options;
  options.write_token = "s3cret";
  RunningServer s(meshes, options);
  auto c = s.client();
  EXPECT_EQ(c.Delete("/api/shapes/ant_081")->status, 401);
  EXPECT_EQ(c.Delete("/api/shapes/ant_081", {{"Authorization", "Bearer s3cres"}})->status, 403);
  EXPECT_EQ(c.Get("/api/shapes/ant_081")->status, 200);
  const httplib::Headers auth = {{"Authorization", "Bearer s3cret"}};
  EXPECT_EQ(c.Post("/api/shapes", auth, upload)->status, 409);  // teddy_162 is stored
  EXPECT_EQ(c.Delete("/api/shapes/teddy_162", auth)->status, 200);
  EXPECT_EQ(c.Get("/api/shapes/teddy_162")->status, 404);
  const auto added = c.Post("/api/shapes", auth, upload);
  ASSERT_EQ(added->status, 201) << added->body;
  EXPECT_EQ(body_of(added)["label"], "bear");
  EXPECT_EQ(body_of(c.Get("/api/shapes"))["total"], kMeshes.size() + 1);
  EXPECT_EQ(c.Delete("/api/shapes/nothere", auth)->status, 404);
}

TEST(HttpServer, NoRequestReachesAFileOutsideTheStore) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  ServeOptions options;
  options.web_root = fixtures::scratch_dir().string();  // holds served.db among others
  RunningServer s(meshes, options);
  auto c = s.client();
  for (const std::string path :
       {"/api/shapes/..%2F..%2Fetc%2Fpasswd", "/api/shapes/%2Fetc%2Fpasswd/surface",
        "/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/api/shapes/..", "/api/nothing"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_TRUE(r->status == 404 || r->status == 400) << path << ": " << r->status;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
}

TEST(HttpServer, EveryAnswerCarriesTheSecurityHeaders) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  RunningServer s(meshes);
  auto c = s.client();
  for (const std::string path : {"/api/shapes", "/api/shapes/nothere", "/api/map"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff") << path;
    const std::string csp = r->get_header_value("Content-Security-Policy");
    EXPECT_NE(csp.find("script-src 'self'"), std::string::npos) << path;
    EXPECT_NE(csp.find("default-src 'self'"), std::string::npos) << path;
  }
}

TEST(HttpServer, AnOversizedBodyIs413AndTheServerGoesOn) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  ServeOptions options;
  options.max_upload_mb = 1;
  RunningServer s(meshes, options);
  auto c = s.client();
  const auto r =
      c.Post("/api/query",
             httplib::MultipartFormDataItems{{"file", std::string(3 << 20, 'x'), "big.off", ""}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_NE(body_of(r)["error"].get<std::string>().find("1 MB"), std::string::npos);
  EXPECT_EQ(s.client().Get("/api/shapes")->status, 200);
}

// A property over the API: malformed, truncated and random multipart bodies (seeded, so every
// run replays the same ones) are each answered below 500, and the server still answers after.
TEST(HttpServer, MalformedAndTruncatedBodiesAreAnswered4xxWithoutACrash) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  ServeOptions options;
  options.write_token = "t";
  RunningServer s(meshes, options);
  const std::string mesh = fixtures::file_bytes(meshes + "/ant_083.off");
  const std::string boundary = "----shapeprintboundary";
  const std::string valid = "--" + boundary +
                            "\r\nContent-Disposition: form-data; name=\"file\"; "
                            "filename=\"ant_083.off\"\r\nContent-Type: text/plain\r\n\r\n" +
                            mesh + "\r\n--" + boundary + "--\r\n";
  std::mt19937_64 rng(20261224);
  const std::vector<std::string> targets = {"/api/query", "/api/overlap", "/api/shapes"};
  for (int trial = 0; trial < 120; ++trial) {
    std::string body;
    switch (trial % 4) {
      case 0:  // truncated anywhere
        body = valid.substr(0, std::uniform_int_distribution<std::size_t>(0, valid.size())(rng));
        break;
      case 1: {  // bytes flipped
        body = valid;
        for (int k = 0; k < 20; ++k)
          body[std::uniform_int_distribution<std::size_t>(0, body.size() - 1)(rng)] =
              static_cast<char>(rng());
        break;
      }
      case 2:  // random bytes
        body.resize(std::uniform_int_distribution<std::size_t>(0, 5000)(rng));
        for (char& ch : body) ch = static_cast<char>(rng());
        break;
      default:  // the mesh cut short inside a well-formed body
        body = "--" + boundary +
               "\r\nContent-Disposition: form-data; name=\"file\"; filename=\"cut.off\"\r\n\r\n" +
               mesh.substr(0, std::uniform_int_distribution<std::size_t>(0, mesh.size())(rng)) +
               "\r\n--" + boundary + "--\r\n";
    }
    auto c = s.client();
    const httplib::Headers auth = {{"Authorization", "Bearer t"}};
    const auto r = c.Post(targets[trial % targets.size()], auth, body,
                          "multipart/form-data; boundary=" + boundary);
    ASSERT_TRUE(r) << "trial " << trial << ": no answer";
    EXPECT_LT(r->status, 500) << "trial " << trial << ": " << r->body;
    // A flip or cut that left a readable mesh is answered (or stored) as any upload.
    if (r->status >= 400) {
      EXPECT_TRUE(json::parse(r->body, nullptr, false).contains("error")) << r->body;
    }
  }
  EXPECT_EQ(s.client().Get("/api/shapes")->status, 200);
}

TEST(HttpServer, UploadsBeyondTheConcurrentLimitWaitTheirTurnAndNoneIsLost) {
  SHAPEPRINT_REQUIRE_MESHES(meshes);
  ServiceOptions one_at_a_time;
  one_at_a_time.max_concurrent_uploads = 1;
  RunningServer s(meshes, {}, one_at_a_time);
  const std::vector<std::string> names = {"ant_083", "fish_224", "hand_185", "octopus_121"};
  std::vector<std::string> firsts(names.size());
  std::vector<int> statuses(names.size(), 0);
  std::vector<std::thread> clients;
  for (std::size_t k = 0; k < names.size(); ++k)
    clients.emplace_back([&, k] {
      auto c = s.client();
      const auto r = c.Post("/api/query", httplib::MultipartFormDataItems{
                                              file_part("file", meshes + "/" + names[k] + ".off")});
      if (!r) return;
      statuses[k] = r->status;
      if (r->status == 200) firsts[k] = body_of(r)["results"][0]["name"];
    });
  for (std::thread& t : clients) t.join();
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(statuses[k], 200) << names[k];
    EXPECT_EQ(firsts[k], names[k]);
  }
}
