// Querying a store directly (store/query_store.h): the exhaustive pass ranks every stored shape
// by its exact estimate, the LSH index finds the close ones while comparing fewer, both give the
// same estimate for a shape, and `Auto` picks between them by the store's threshold.
#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

#include "scratch.h"
#include "shapeprint/retrieval/packed_fingerprints.h"
#include "shapeprint/store/query_store.h"
#include "store_fixtures.h"

using namespace shapeprint;
using namespace shapeprint::fixtures;

namespace {

/// A store of 200 unrelated fingerprints and four variants of `query` sharing 90, 60, 35 and
/// 10 % of its components.
class QueryStore : public testing::Test {
 protected:
  void SetUp() override {
    store_ = create_store((scratch_dir() / "store.db").string(), small_header());
    std::vector<StoredShape> shapes;
    for (int i = 0; i < 200; ++i)
      shapes.push_back(stored(synthetic("other" + std::to_string(i), 100 + i)));
    const double shared[] = {0.9, 0.6, 0.35, 0.1};
    for (int k = 0; k < 4; ++k)
      shapes.push_back(
          stored(synthetic("variant" + std::to_string(k), 10 + k, &query_, shared[k])));
    store_->add(shapes);
    for (const ShapeRecord& r : store_->list()) name_of_[r.id] = r.name;
  }

  std::vector<std::string> names(const StoreQueryResult& r) const {
    std::vector<std::string> out;
    for (const Match& m : r.matches) out.push_back(name_of_.at(m.id));
    return out;
  }

  const Fingerprint query_ = synthetic("query", 1);
  std::unique_ptr<FingerprintStore> store_;
  std::map<std::int64_t, std::string> name_of_;
};

}  // namespace

TEST_F(QueryStore, TheExhaustivePassRanksEveryShapeByItsEstimate) {
  const StoreQueryResult all = query_store(*store_, query_, 3, 0.0, QueryMethod::Exhaustive);
  EXPECT_FALSE(all.used_index);
  EXPECT_EQ(all.compared, 204u);
  EXPECT_EQ(names(all), (std::vector<std::string>{"variant0", "variant1", "variant2"}));
  EXPECT_NEAR(all.matches[0].resemblance, 0.9, 0.06);  // m = 200: about 0.02 standard deviation
  EXPECT_NEAR(all.matches[1].resemblance, 0.6, 0.1);
  EXPECT_NEAR(all.matches[2].resemblance, 0.35, 0.1);
  for (const Match& m : all.matches)
    EXPECT_DOUBLE_EQ(m.resemblance, static_cast<double>(m.matches) / small_params().m);

  // The threshold keeps only those at or above it, however large `top`.
  const StoreQueryResult close = query_store(*store_, query_, 100, 0.5, QueryMethod::Exhaustive);
  EXPECT_EQ(names(close), (std::vector<std::string>{"variant0", "variant1"}));
}

TEST_F(QueryStore, TheIndexFindsTheCloseShapesComparingFewerWithTheSameEstimates) {
  const StoreQueryResult exhaustive =
      query_store(*store_, query_, 10, 0.3, QueryMethod::Exhaustive);
  const StoreQueryResult index = query_store(*store_, query_, 10, 0.3, QueryMethod::Index);
  EXPECT_TRUE(index.used_index);
  EXPECT_LT(index.compared, 20u);  // the candidates, not the 204 stored
  ASSERT_EQ(names(index), names(exhaustive));
  for (std::size_t i = 0; i < index.matches.size(); ++i)
    EXPECT_EQ(index.matches[i].resemblance, exhaustive.matches[i].resemblance);
}

TEST_F(QueryStore, AutoUsesTheIndexOnlyAtOrAboveTheStoresThreshold) {
  const double threshold = store_->header().lsh_threshold;
  EXPECT_TRUE(query_store(*store_, query_, 5, threshold, QueryMethod::Auto).used_index);
  const StoreQueryResult below = query_store(*store_, query_, 5, threshold / 3, QueryMethod::Auto);
  EXPECT_FALSE(below.used_index);
  EXPECT_EQ(below.compared, 204u);
}

TEST_F(QueryStore, AQueryThatSharesNothingFindsNothing) {
  const StoreQueryResult r =
      query_store(*store_, synthetic("stranger", 999), 5, 0.3, QueryMethod::Index);
  EXPECT_TRUE(r.matches.empty());
}

TEST(QueryMethod, ParsesTheThreeNamesAndRefusesOthers) {
  EXPECT_EQ(query_method_from_string("index"), QueryMethod::Index);
  EXPECT_EQ(query_method_from_string("exhaustive"), QueryMethod::Exhaustive);
  EXPECT_EQ(query_method_from_string("auto"), QueryMethod::Auto);
  EXPECT_THROW(query_method_from_string("lsh"), std::invalid_argument);
}
