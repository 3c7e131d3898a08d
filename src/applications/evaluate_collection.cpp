#include "shapeprint/applications/evaluate_collection.h"

#include "shapeprint/util/error.h"

namespace shapeprint {

RetrievalEvaluation evaluate_collection(const Collection& collection, const std::string& where) {
  std::vector<std::string> labels;
  for (const ShapeRecord& r : collection.shapes) labels.push_back(r.label);
  RetrievalEvaluation e = evaluate_retrieval(collection.resemblance, labels);
  if (e.overall.queries == 0)
    throw InputError(where,
                     "no class has two labelled shapes; give labels (db add --labels, or "
                     "--labels here)");
  return e;
}

}  // namespace shapeprint
