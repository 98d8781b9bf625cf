// ExpressionError: the one exception type of the expression layer (parser and ExpressionModel).
//
// Every error names the case-file key it came from and, where it applies, the 1-based character
// column inside the expression string, so that a user sees e.g.
//   model.equations.x: position 7: unknown name 'z'
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

namespace models {

/// A bad expression or a bad model definition.
/// what() = key + ": position " + position + ": " + reason (position 0 when no column applies).
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(std::string key, int position, std::string reason);

  /// Case-file key of the offending value, e.g. "model.equations.x" or "model.parameters.b".
  const std::string& key() const noexcept { return key_; }
  /// 1-based character (UTF-8 code point) column in the expression; 0 = not about a column.
  int position() const noexcept { return position_; }
  /// The reason alone, e.g. "unknown name 'z'".
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string key_;
  int position_;
  std::string reason_;
};

namespace expr_detail {
/// Concatenates text pieces into one message. (Used instead of chains of `+`, for which
/// g++ 12 -O2 emits a false -Wrestrict warning on `"literal" + std::string&&`.)
template <class... S>
std::string cat(const S&... pieces) {
  std::string r;
  (r.append(std::string_view(pieces)), ...);
  return r;
}
}  // namespace expr_detail

}  // namespace models
