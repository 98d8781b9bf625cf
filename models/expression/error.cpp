// ExpressionError: message assembly.
#include "models/expression/error.hpp"

#include <utility>

namespace models {

ExpressionError::ExpressionError(std::string key, int position, std::string reason)
    : std::runtime_error(expr_detail::cat(key, ": position ", std::to_string(position), ": ", reason)),
      key_(std::move(key)),
      position_(position),
      reason_(std::move(reason)) {}

}  // namespace models
