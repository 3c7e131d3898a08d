#include "shapeprint/store/fingerprint_for_store.h"

#include <algorithm>
#include <cmath>

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

namespace shapeprint {

namespace {

/// The largest distance between two of the fingerprint's shingle centres.
double centre_spread(const Fingerprint& fp) {
  double widest = 0;
  for (std::size_t i = 0; i < fp.entries.size(); ++i)
    for (std::size_t j = i + 1; j < fp.entries.size(); ++j)
      widest = std::max(widest,
                        static_cast<double>((fp.entries[i].centre - fp.entries[j].centre).norm()));
  return widest;
}

}  // namespace

void require_storable(const Fingerprint& fp, const FingerprintStore& store) {
  store.require_compatible(fp);
  const Normalization normalization = store.header().normalization;
  const std::string made_without = "fingerprint '" + fp.name + "' was not made with the " +
                                   to_string(normalization) + " normalisation of " +
                                   store.location() + ": ";
  const std::string remedy = "; give the mesh itself, which is normalised as the store asks";
  if (normalization == Normalization::Area && std::abs(fp.area - 1.0) > 0.01)
    throw IncompatibleError(made_without + "its surface area is " + significant(fp.area) +
                            ", not 1" + remedy);
  if (normalization == Normalization::Diagonal) {
    // Centres lie on the surface, so none are farther apart than the box's diagonal, and m
    // samples of a whole shape spread over most of it.
    const double spread = centre_spread(fp);
    if (spread > 1.01 || spread < 0.2)
      throw IncompatibleError(made_without + "its shingle centres lie up to " +
                              significant(spread) +
                              " apart, where a unit diagonal allows at most 1" + remedy);
  }
}

Fingerprint fingerprint_for_store(const std::string& path, const FingerprintStore& store,
                                  const ReadOptions& read) {
  if (is_fingerprint_file(path)) {
    Fingerprint fp = read_fingerprint(path);
    fp.name = shape_name(path);  // the store's names are file names (docs/database.md)
    require_storable(fp, store);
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
