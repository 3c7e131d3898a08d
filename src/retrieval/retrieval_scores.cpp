#include "shapeprint/retrieval/retrieval_scores.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace shapeprint {
namespace {

void accumulate(RetrievalScores& into, const RetrievalScores& one) {
  into.nn += one.nn;
  into.first_tier += one.first_tier;
  into.second_tier += one.second_tier;
  into.e_measure += one.e_measure;
  into.dcg += one.dcg;
  ++into.queries;
}

void average(RetrievalScores& s) {
  if (s.queries == 0) return;
  const double n = static_cast<double>(s.queries);
  s.nn /= n, s.first_tier /= n, s.second_tier /= n, s.e_measure /= n, s.dcg /= n;
}

}  // namespace

RetrievalEvaluation evaluate_retrieval(const std::vector<std::vector<double>>& similarity,
                                       const std::vector<std::string>& labels) {
  const std::size_t n = labels.size();
  if (similarity.size() != n) throw std::invalid_argument("similarity and labels differ in size");
  std::vector<std::size_t> labelled;
  std::map<std::string, std::size_t> class_size;
  for (std::size_t i = 0; i < n; ++i)
    if (!labels[i].empty()) labelled.push_back(i), ++class_size[labels[i]];

  RetrievalEvaluation out;
  for (std::size_t q : labelled) {
    const std::size_t relevant = class_size[labels[q]] - 1;
    if (relevant == 0) continue;
    std::vector<std::size_t> ranked;
    for (std::size_t i : labelled)
      if (i != q) ranked.push_back(i);
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
      return similarity[q][a] > similarity[q][b];
    });
    auto hits_in = [&](std::size_t k) {
      std::size_t hits = 0;
      for (std::size_t i = 0; i < std::min(k, ranked.size()); ++i)
        hits += labels[ranked[i]] == labels[q];
      return static_cast<double>(hits);
    };
    RetrievalScores one;
    one.nn = labels[ranked[0]] == labels[q] ? 1.0 : 0.0;
    one.first_tier = hits_in(relevant) / relevant;
    one.second_tier = hits_in(2 * relevant) / relevant;
    const double in32 = hits_in(32);
    const double precision = in32 / 32.0, recall = in32 / relevant;
    one.e_measure = in32 > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
    double dcg = 0, ideal = 0;
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      const double discount = i == 0 ? 1.0 : 1.0 / std::log2(static_cast<double>(i + 1));
      if (labels[ranked[i]] == labels[q]) dcg += discount;
      if (i < relevant) ideal += discount;
    }
    one.dcg = dcg / ideal;
    accumulate(out.overall, one);
    accumulate(out.per_class[labels[q]], one);
  }
  average(out.overall);
  for (auto& [name, s] : out.per_class) average(s);
  return out;
}

}  // namespace shapeprint
