// Retrieval scores of a labelled collection: every labelled shape queries all the others by
// estimated resemblance (leave-one-out, the Princeton Shape Benchmark's measures).
#pragma once

#include <string>

#include "shapeprint/applications/shape_store.h"
#include "shapeprint/retrieval/retrieval_scores.h"

namespace shapeprint {

/// Scores overall and per class. Throws InputError(`where`) when no class has two labelled
/// shapes, so that nothing could be scored.
RetrievalEvaluation evaluate_collection(const Collection& collection, const std::string& where);

}  // namespace shapeprint
