// Rank statistics for judging resemblance against ground truth.
#pragma once

#include <vector>

namespace shapeprint {

/// Area under the ROC curve: the probability that a random positive scores higher than a random
/// negative (ties count one half). NaN when either class is empty.
double roc_auc(const std::vector<double>& positive_scores,
               const std::vector<double>& negative_scores);

/// Spearman's rank correlation of `x` and `y` (equal sizes; ties get mean ranks).
double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace shapeprint
