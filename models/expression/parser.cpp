// Lexer and recursive-descent parser of the expression grammar (see parser.hpp).
#include "models/expression/parser.hpp"

#include <array>
#include <charconv>
#include <numbers>
#include <string>
#include <unordered_map>

namespace models {

namespace {
using expr_detail::cat;

constexpr std::array<FunctionInfo, 16> kFunctions{{
    {"exp", Op::Exp, 1},   {"log", Op::Log, 1},     {"sqrt", Op::Sqrt, 1}, {"sin", Op::Sin, 1},
    {"cos", Op::Cos, 1},   {"tan", Op::Tan, 1},     {"asin", Op::Asin, 1}, {"acos", Op::Acos, 1},
    {"atan", Op::Atan, 1}, {"atan2", Op::Atan2, 2}, {"sinh", Op::Sinh, 1}, {"cosh", Op::Cosh, 1},
    {"tanh", Op::Tanh, 1}, {"abs", Op::Abs, 1},     {"min", Op::Min, 2},   {"max", Op::Max, 2},
}};

const FunctionInfo* find_function(std::string_view name) {
  for (const FunctionInfo& f : kFunctions) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

enum class Tok { Number, Name, Plus, Minus, Star, Slash, Caret, LParen, RParen, Comma, End };

struct Token {
  Tok kind = Tok::End;
  std::size_t begin = 0;  // byte offsets into the text
  std::size_t end = 0;
  double number = 0.0;
};

/// Recursive-descent parser with a one-token look-ahead; tokens are read on demand, so the
/// first error in reading order is the one reported.
class Parser {
 public:
  Parser(ExprGraph& graph, std::string_view text, std::span<const std::string> variables,
         const std::string& key)
      : graph_(graph), text_(text), key_(key) {
    for (std::size_t i = 0; i < variables.size(); ++i) names_.emplace(variables[i], static_cast<int>(i));
  }

  NodeId parse() {
    advance();
    if (tok_.kind == Tok::End) fail(0, "empty expression", 1);
    const NodeId root = parse_expr();
    if (tok_.kind == Tok::RParen) fail(tok_.begin, "unbalanced parentheses: ')' without matching '('");
    if (tok_.kind != Tok::End) fail(tok_.begin, cat("unexpected ", describe(tok_), " after a complete expression"));
    return root;
  }

 private:
  // --- errors -----------------------------------------------------------------------------
  /// 1-based column of byte offset `at`, counting UTF-8 code points (continuation bytes skipped).
  int column(std::size_t at) const {
    int col = 1;
    for (std::size_t i = 0; i < at && i < text_.size(); ++i) {
      if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++col;
    }
    return col;
  }
  [[noreturn]] void fail(std::size_t at, const std::string& reason, int forced_column = -1) const {
    throw ExpressionError(key_, forced_column > 0 ? forced_column : column(at), reason);
  }
  std::string describe(const Token& t) const {
    if (t.kind == Tok::End) return "end of expression";
    return cat("'", text_.substr(t.begin, t.end - t.begin), "'");
  }

  // --- lexer ------------------------------------------------------------------------------
  void advance() {
    std::size_t i = tok_.end;
    while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\n' || text_[i] == '\r')) ++i;
    tok_ = Token{.kind = Tok::End, .begin = i, .end = i};
    if (i == text_.size()) return;
    const char c = text_[i];
    if (is_digit(c) || (c == '.' && i + 1 < text_.size() && is_digit(text_[i + 1]))) {
      lex_number(i);
      return;
    }
    if (is_alpha(c)) {
      std::size_t j = i + 1;
      while (j < text_.size() && (is_alpha(text_[j]) || is_digit(text_[j]))) ++j;
      tok_ = Token{.kind = Tok::Name, .begin = i, .end = j};
      return;
    }
    Tok kind = Tok::End;
    switch (c) {
      case '+': kind = Tok::Plus; break;
      case '-': kind = Tok::Minus; break;
      case '*': kind = Tok::Star; break;
      case '/': kind = Tok::Slash; break;
      case '^': kind = Tok::Caret; break;
      case '(': kind = Tok::LParen; break;
      case ')': kind = Tok::RParen; break;
      case ',': kind = Tok::Comma; break;
      default: {
        std::size_t j = i + 1;  // the whole UTF-8 sequence, so the message shows the character
        while (j < text_.size() && (static_cast<unsigned char>(text_[j]) & 0xC0) == 0x80) ++j;
        fail(i, cat("unexpected character '", text_.substr(i, j - i), "'"));
      }
    }
    tok_ = Token{.kind = kind, .begin = i, .end = i + 1};
  }

  void lex_number(std::size_t i) {
    std::size_t j = i;
    while (j < text_.size() && is_digit(text_[j])) ++j;
    if (j < text_.size() && text_[j] == '.') {
      ++j;
      while (j < text_.size() && is_digit(text_[j])) ++j;
    }
    if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < text_.size() && (text_[k] == '+' || text_[k] == '-')) ++k;
      if (k < text_.size() && is_digit(text_[k])) {
        while (k < text_.size() && is_digit(text_[k])) ++k;
        j = k;
      } else {
        fail(i, cat("malformed number '", text_.substr(i, k - i), "'"));
      }
    }
    // "2x", "1.2.3": a number glued to a name or another '.' is a typo, not two tokens.
    if (j < text_.size() && (is_alpha(text_[j]) || text_[j] == '.')) {
      std::size_t k = j;
      while (k < text_.size() && (is_alpha(text_[k]) || is_digit(text_[k]) || text_[k] == '.')) ++k;
      fail(i, cat("malformed number '", text_.substr(i, k - i), "'"));
    }
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(text_.data() + i, text_.data() + j, v);
    if (ec != std::errc() || ptr != text_.data() + j) {
      fail(i, cat("number out of range '", text_.substr(i, j - i), "'"));
    }
    tok_ = Token{.kind = Tok::Number, .begin = i, .end = j, .number = v};
  }

  // --- grammar ----------------------------------------------------------------------------
  /// Guards the recursion: a pathological "((((...))))" or "----x" must not overflow the stack.
  struct Depth {
    explicit Depth(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxDepth) p_.fail(p_.tok_.begin, "expression nested too deeply");
    }
    ~Depth() { --p_.depth_; }
    Parser& p_;
  };
  static constexpr int kMaxDepth = 500;

  NodeId parse_expr() {
    Depth guard(*this);
    NodeId lhs = parse_term();
    while (tok_.kind == Tok::Plus || tok_.kind == Tok::Minus) {
      const Op op = tok_.kind == Tok::Plus ? Op::Add : Op::Sub;
      advance();
      lhs = graph_.binary(op, lhs, parse_term());
    }
    return lhs;
  }

  NodeId parse_term() {
    NodeId lhs = parse_unary();
    while (tok_.kind == Tok::Star || tok_.kind == Tok::Slash) {
      const Op op = tok_.kind == Tok::Star ? Op::Mul : Op::Div;
      advance();
      lhs = graph_.binary(op, lhs, parse_unary());
    }
    return lhs;
  }

  NodeId parse_unary() {
    Depth guard(*this);
    if (tok_.kind == Tok::Minus) {
      advance();
      return graph_.neg(parse_unary());
    }
    if (tok_.kind == Tok::Plus) {
      advance();
      return parse_unary();
    }
    return parse_power();
  }

  NodeId parse_power() {
    const NodeId base = parse_primary();
    if (tok_.kind != Tok::Caret) return base;
    advance();
    return graph_.binary(Op::Pow, base, parse_exponent());
  }

  NodeId parse_exponent() {
    Depth guard(*this);
    if (tok_.kind == Tok::Minus) {
      advance();
      return graph_.neg(parse_exponent());
    }
    if (tok_.kind == Tok::Plus) {
      advance();
      return parse_exponent();
    }
    return parse_power();
  }

  NodeId parse_primary() {
    const Token t = tok_;
    switch (t.kind) {
      case Tok::Number:
        advance();
        return graph_.constant(t.number);
      case Tok::Name: return parse_name(t);
      case Tok::LParen: {
        advance();
        const NodeId inner = parse_expr();
        expect_close(t, "')'");
        return inner;
      }
      default: fail(t.begin, cat("expected an operand, found ", describe(t)));
    }
  }

  /// After the contents of a '(' opened by token `open`: consume ')' or report why not.
  void expect_close(const Token& open, const char* what) {
    if (tok_.kind == Tok::RParen) {
      advance();
      return;
    }
    if (tok_.kind == Tok::End) fail(open.begin, "unbalanced parentheses: '(' is never closed");
    fail(tok_.begin, cat("expected ", what, " or an operator, found ", describe(tok_)));
  }

  NodeId parse_name(const Token& t) {
    const std::string_view name = text_.substr(t.begin, t.end - t.begin);
    advance();
    const bool call = tok_.kind == Tok::LParen;
    if (const FunctionInfo* f = find_function(name)) {
      if (!call) fail(t.begin, cat("function '", name, "' needs arguments: ", name, "(...)"));
      return parse_call(t, *f);
    }
    const auto it = names_.find(name);
    const bool known = it != names_.end() || name == "pi";
    if (call) {
      fail(t.begin, known ? cat("'", name, "' is not a function") : cat("unknown function '", name, "'"));
    }
    if (it != names_.end()) return graph_.variable(it->second);
    if (name == "pi") return graph_.constant(std::numbers::pi);
    fail(t.begin, cat("unknown name '", name, "'"));
  }

  NodeId parse_call(const Token& name_tok, const FunctionInfo& f) {
    const Token open = tok_;
    advance();
    std::array<NodeId, 2> args{-1, -1};
    int n = 0;
    if (tok_.kind != Tok::RParen) {
      for (;;) {
        const NodeId arg = parse_expr();
        if (n < 2) args[static_cast<std::size_t>(n)] = arg;
        ++n;
        if (tok_.kind != Tok::Comma) break;
        advance();
      }
    }
    expect_close(open, "',' or ')'");
    if (n != f.args) {
      fail(name_tok.begin, cat("function '", f.name, "' takes ", std::to_string(f.args),
                                   f.args == 1 ? " argument" : " arguments", ", got ", std::to_string(n)));
    }
    return f.args == 1 ? graph_.unary(f.op, args[0]) : graph_.binary(f.op, args[0], args[1]);
  }

  ExprGraph& graph_;
  std::string_view text_;
  const std::string& key_;
  std::unordered_map<std::string_view, int> names_;
  Token tok_;
  int depth_ = 0;
};

}  // namespace

std::span<const FunctionInfo> expression_functions() {
  return kFunctions;
}

bool is_reserved_name(std::string_view name) { return name == "pi" || find_function(name) != nullptr; }

bool is_identifier(std::string_view name) {
  if (name.empty() || !is_alpha(name[0])) return false;
  for (char c : name) {
    if (!is_alpha(c) && !is_digit(c)) return false;
  }
  return true;
}

NodeId parse_expression(ExprGraph& graph, std::string_view text,
                        std::span<const std::string> variables, const std::string& key) {
  return Parser(graph, text, variables, key).parse();
}

}  // namespace models
