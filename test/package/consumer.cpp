// Fingerprints a mesh given on the command line, stores it in a new SQLite store and queries the
// store with it: prints the version, the shingle count and the best match's resemblance.
#include <cstdio>

#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/store/fingerprint_store.h"
#include "shapeprint/version.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer MESH STORE\n");
    return 2;
  }
  using namespace shapeprint;
  const Surface surface = read_surface(argv[1]);
  ParameterRequest request;
  request.base.m = 100;
  const FingerprintParams params = resolve_parameters(request, bounding_box_diagonal(surface));
  const Fingerprint fingerprint = fingerprint_surface(surface, params);
  StoreHeader header;
  header.params = params;
  header.lsh = choose_lsh_bands(params.m, header.lsh_threshold);
  auto store = create_store(argv[2], header);
  StoredShape shape;
  shape.record.name = fingerprint.name;
  shape.fingerprint = fingerprint;
  store->add({shape});
  const auto matches = store->load_keys({}).query(store->stored_keys(fingerprint), 1, 0.0);
  std::printf("%s\nshingles %zu\nbest %.3f\n", version_line().c_str(), fingerprint.num_shingles,
              matches.empty() ? 0.0 : matches[0].resemblance);
  return 0;
}
