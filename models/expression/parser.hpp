// Parser of the case-file expression grammar (mission.md, "Case files (TOML)").
//
//   expr    := term  (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power          -x^2 = -(x^2): '^' binds tighter than unary minus
//   power   := primary ['^' exponent]             2^3^2 = 2^(3^2): right-associative
//   exponent:= ('-' | '+') exponent | power       2^-1 = 2^(-1)
//   primary := number | name | function '(' expr {',' expr} ')' | '(' expr ')'
//   number  := digits ['.' digits] [('e'|'E') ['+'|'-'] digits]  |  '.' digits [...]
//   name    := [A-Za-z_][A-Za-z0-9_]*             a variable or the constant pi
// Functions: exp log (natural) sqrt sin cos tan asin acos atan sinh cosh tanh abs (1 argument),
// atan2(y, x) min max (2 arguments). Whitespace is ignored between tokens.
//
// The parser builds nodes directly in an ExprGraph (so simplification and sharing apply from
// the start); it keeps no tree of its own.
#pragma once
#include <span>
#include <string>
#include <string_view>

#include "models/expression/error.hpp"
#include "models/expression/graph.hpp"

namespace models {

/// One function of the grammar.
struct FunctionInfo {
  std::string_view name;  ///< as written, e.g. "atan2"
  Op op;                  ///< the DAG operation
  int args;               ///< number of arguments (1 or 2)
};

/// The functions of the grammar, in the order of the table above.
std::span<const FunctionInfo> expression_functions();

/// True for names that may not be given to a state or parameter: function names and `pi`.
bool is_reserved_name(std::string_view name);

/// True when `name` matches [A-Za-z_][A-Za-z0-9_]* (the only names an expression can refer to).
bool is_identifier(std::string_view name);

/// Parses `text` into `graph` and returns the root. The name variables[i] becomes
/// graph.variable(i); any other name (except `pi`) is an error.
/// Throws ExpressionError{key, column, reason} with the 1-based column of the offending token
/// (the column just past the end for a premature end; 1 for an empty expression).
NodeId parse_expression(ExprGraph& graph, std::string_view text,
                        std::span<const std::string> variables, const std::string& key);

}  // namespace models
