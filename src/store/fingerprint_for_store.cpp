#include "shapeprint/store/fingerprint_for_store.h"

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

Fingerprint fingerprint_for_store(const std::string& path, const FingerprintStore& store,
                                  const ReadOptions& read) {
  if (is_fingerprint_file(path)) {
    Fingerprint fp = read_fingerprint(path);
    store.require_compatible(fp);
    return fp;
  }
  return fingerprint_for_store(read_surface(path, read), store);
}

Fingerprint fingerprint_for_store(const Surface& surface, const FingerprintStore& store) {
  const std::uint32_t stored = store.header().params.algorithm;
  if (stored != kAlgorithmVersion)
    throw IncompatibleError(store.location() + ": holds fingerprints of algorithm " +
                            std::to_string(stored) + ", and this build computes algorithm " +
                            std::to_string(kAlgorithmVersion) +
                            "; create a new database and add the shapes to it again");
  // fingerprint_surface names the fingerprint after the file the surface was read from.
  return fingerprint_surface(normalized(surface, store.header().normalization),
                             store.header().params);
}

}  // namespace shapeprint
