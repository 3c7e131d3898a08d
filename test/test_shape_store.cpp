// applications/shape_store.h: a store made, filled and searched as `db` does it.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "scratch.h"
#include "shapeprint/applications/shape_store.h"
#include "test_support.h"

using namespace shapeprint;

TEST(ShapeStore, TheHeaderNeedsLengthsUnlessShapesAreNormalised) {
  StoreRequest r;
  EXPECT_THROW(make_store_header(r), std::invalid_argument);
  r.batch.request.delta = 0.01;
  r.batch.request.rho = 0.2;
  EXPECT_EQ(make_store_header(r).params.shingles.rho, 0.2);
  StoreRequest normalised;
  normalised.normalization = Normalization::Diagonal;
  const StoreHeader h = make_store_header(normalised);
  EXPECT_DOUBLE_EQ(h.params.shingles.rho, ParameterRequest{}.rho_fraction);  // of a unit diagonal
  normalised.batch.rhos = {0.1, 0.2};
  EXPECT_THROW(make_store_header(normalised), std::invalid_argument);
  normalised.batch.rhos = {0.1};
  normalised.lsh_bands = 10;
  const StoreHeader banded = make_store_header(normalised);
  EXPECT_EQ(banded.params.shingles.rho, 0.1);
  EXPECT_EQ(banded.lsh.bands, 10);
  EXPECT_EQ(banded.lsh.rows, banded.params.m / 10);
}

TEST(ShapeStore, AddReturnsWhatItStoredAndASearchFindsEachShapeFirst) {
  SHAPEPRINT_REQUIRE_DATA(res3, "bunny/reconstruction/bun_zipper_res3.ply");
  SHAPEPRINT_REQUIRE_DATA(wolf, "articulated/tosca/wolf0.off");
  const std::string db = (fixtures::scratch_dir() / "shapes.db").string();
  StoreRequest request;
  request.normalization = Normalization::Diagonal;
  request.batch.request.base.m = 200;
  const auto store = create_store(db, make_store_header(request));
  AddOptions options;
  options.label = "animal";
  options.labels = {{"wolf0", "wolf"}};
  SkippedInputs skipped;
  const std::string missing = (fixtures::scratch_dir() / "missing.off").string();
  const std::vector<ShapeRecord> added =
      add_to_store(*store, {res3, missing, wolf}, options, &skipped);
  ASSERT_EQ(added.size(), 2u);
  EXPECT_EQ(skipped.size(), 1u);
  EXPECT_EQ(added[0].name, "bun_zipper_res3");
  EXPECT_EQ(added[0].label, "animal");
  EXPECT_EQ(added[1].label, "wolf");
  EXPECT_EQ(added[1].source, wolf);
  EXPECT_GT(added[1].shingles, 0u);
  ASSERT_EQ(store->list().size(), 2u);
  // Without `skipped` one bad file stores nothing.
  EXPECT_THROW(add_to_store(*store, {missing}, options), InputError);
  EXPECT_EQ(store->list().size(), 2u);

  for (const std::string& path : {res3, wolf}) {
    const StoreSearch found = search_store(*store, fingerprint_for_store(path, *store));
    ASSERT_EQ(found.hits.size(), 2u);
    EXPECT_EQ(found.hits[0].record.source, path);
    EXPECT_EQ(found.hits[0].resemblance, 1.0);
    EXPECT_GT(found.hits[0].resemblance, found.hits[1].resemblance);
  }
  SearchOptions one;
  one.top = 1;
  one.method = query_method_from_string("exhaustive");
  const StoreSearch top = search_store(*store, fingerprint_for_store(wolf, *store), one);
  EXPECT_EQ(top.hits.size(), 1u);
  EXPECT_FALSE(top.used_index);
  EXPECT_EQ(top.compared, 2u);
}

TEST(ShapeStore, ResemblanceBlocksOfATilingGiveEveryPairOnceAsTheWholeMatrixDoes) {
  StoreRequest request;
  request.normalization = Normalization::Diagonal;
  request.batch.request.base.m = 200;
  const auto store =
      create_store((fixtures::scratch_dir() / "blocks.db").string(), make_store_header(request));
  const int m = store->header().params.m;
  std::mt19937_64 rng(11);
  const std::vector<std::uint64_t> base = fixtures::synthetic_keys(rng, m, nullptr, 0);
  std::vector<StoredShape> shapes;
  for (int i = 0; i < 11; ++i) {
    StoredShape s;
    s.record.name = "s" + std::to_string(i);
    s.fingerprint = fixtures::synthetic_fingerprint(
        store->header().params, s.record.name, fixtures::synthetic_keys(rng, m, &base, 0.08 * i));
    shapes.push_back(std::move(s));
  }
  store->add(shapes);
  const Collection whole = load_collection(*store);
  for (const double least : {0.0, 0.3}) {
    std::map<std::pair<std::string, std::string>, double> tiled;
    const std::size_t block = 4;
    for (std::size_t i = 0; i < 11; i += block)
      for (std::size_t j = i; j < 11; j += block)
        for (const ResemblancePair& p :
             resemblance_block(*store, {i, i + block}, {j, j + block}, least)) {
          EXPECT_TRUE(tiled.emplace(std::pair{p.a, p.b}, p.resemblance).second)
              << p.a << " " << p.b << " twice";
          EXPECT_EQ(p.resemblance, static_cast<double>(p.matches) / m);
        }
    std::size_t expected = 0;
    for (std::size_t a = 0; a < 11; ++a)
      for (std::size_t b = a + 1; b < 11; ++b) {
        const double r = whole.resemblance[a][b];
        if (r < least) continue;
        ++expected;
        const auto it = tiled.find({whole.shapes[a].name, whole.shapes[b].name});
        ASSERT_NE(it, tiled.end()) << whole.shapes[a].name << " " << whole.shapes[b].name;
        EXPECT_EQ(it->second, r);
      }
    EXPECT_EQ(tiled.size(), expected);
    if (least == 0) {
      EXPECT_EQ(expected, 55u);  // every pair of 11
    } else {
      EXPECT_GT(expected, 0u);
      EXPECT_LT(expected, 55u);
    }
  }
  EXPECT_TRUE(resemblance_block(*store, {20, 30}, {20, 30}, 0).empty());
  EXPECT_THROW(resemblance_block(*store, {5, 2}, {0, 11}, 0), std::invalid_argument);
}
