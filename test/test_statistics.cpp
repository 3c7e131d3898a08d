// ROC AUC and Spearman correlation against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "shapeprint/util/statistics.h"

using namespace shapeprint;

TEST(Statistics, RocAucCountsOrderedPairsWithTiesAsHalf) {
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8}, {0.1, 0.2}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.1}, {0.9}), 0.0);
  // positives {3, 1} vs negatives {2, 1}: (3>2) + (3>1) + (1<2: 0) + (1=1: 0.5) = 2.5 of 4.
  EXPECT_DOUBLE_EQ(roc_auc({3, 1}, {2, 1}), 2.5 / 4);
  EXPECT_TRUE(std::isnan(roc_auc({}, {1.0})));
}

TEST(Statistics, SpearmanIsRankBased) {
  EXPECT_NEAR(spearman_correlation({1, 2, 3, 4}, {10, 100, 1000, 10000}), 1.0, 1e-12);
  EXPECT_NEAR(spearman_correlation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-12);
  // x ranks 0..4, y = {1, 3, 2, 5, 4} ranks {0, 2, 1, 4, 3}: d^2 sum 4, rho = 1 - 6*4/(5*24).
  EXPECT_NEAR(spearman_correlation({1, 2, 3, 4, 5}, {1, 3, 2, 5, 4}), 0.8, 1e-12);
  EXPECT_THROW(spearman_correlation({1}, {1}), std::invalid_argument);
}
