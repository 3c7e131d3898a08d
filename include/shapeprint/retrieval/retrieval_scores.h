// Leave-one-out retrieval scores of the Princeton Shape Benchmark (Shilane et al. 2004): every
// labelled shape queries all the others, ranked by similarity, and its class is the relevant set.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace shapeprint {

/// Fractions in [0, 1], averaged over queries. With C the query's class size (itself included)
/// and the ranked list excluding the query:
///  nn           the first result is of the query's class;
///  first_tier   share of the class among the first C - 1 results;
///  second_tier  share of the class among the first 2 (C - 1) results;
///  e_measure    2 P R / (P + R) over the first 32 results (P: precision, R: recall);
///  dcg          sum_i rel_i / log2(i) (i >= 2; rel_1 counts 1) over the ideal ordering's value.
struct RetrievalScores {
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0;
  std::size_t queries = 0;
};

struct RetrievalEvaluation {
  RetrievalScores overall;
  std::map<std::string, RetrievalScores> per_class;
};

/// `similarity`: n x n (higher is more similar; the diagonal is ignored); `labels`: n class names.
/// Shapes with an empty label are left out entirely; shapes alone in their class are not queries.
/// Ties rank the lower index first.
RetrievalEvaluation evaluate_retrieval(const std::vector<std::vector<double>>& similarity,
                                       const std::vector<std::string>& labels);

}  // namespace shapeprint
