#include "shapeprint/util/error.h"

namespace shapeprint {

InputError::InputError(const std::string& file, const std::string& problem)
    : std::runtime_error(file + ": " + problem), file_(file) {}

}  // namespace shapeprint
