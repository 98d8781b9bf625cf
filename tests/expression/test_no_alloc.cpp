// Evaluation does not allocate: the tapes run on workspaces sized at construction.
//
// This file replaces the global operator new/delete of the test executable with counting
// versions (forwarding to malloc/free). That sees every std container allocation; the
// evaluation paths create no Eigen temporaries (all scratch is preallocated), which the same
// count would not see, as Eigen allocates with malloc directly.
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "models/expression/compiled_expression.hpp"
#include "tests/expression/models_fixture.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

TEST_CASE("rhs - jacobian - param_derivative - B and C do not allocate" * doctest::test_suite("expression")) {
  const long at_start = g_news.load();
  const models::ExpressionModel m = expr_test::all_functions();
  REQUIRE(g_news.load() > at_start);  // the counter sees allocations (construction allocates)
  const Eigen::VectorXd x = Eigen::Vector3d(0.3, -0.7, 1.1), p = m.default_params();
  const Eigen::VectorXd a = Eigen::Vector3d(1, 2, 3), b = Eigen::Vector3d(-1, 0.5, 0.2);
  Eigen::VectorXd f(3);
  Eigen::MatrixXd J(3, 3);
  m.rhs(x, p, f);  // warm-up (nothing is lazily allocated, but make the claim about steady state)
  const long before = g_news.load();
  for (int k = 0; k < 10; ++k) {
    m.rhs(x, p, f);
    m.jacobian(x, p, J);
    m.rhs_and_jacobian(x, p, f, J);
    m.param_derivative(x, p, 1, f);
    m.second_derivative(x, p, a, b, f);
    m.second_derivative(x, p, a, a, f);
    m.third_derivative(x, p, a, b, a, f);
  }
  CHECK(g_news.load() == before);
}

TEST_CASE("CompiledExpression evaluation does not allocate" * doctest::test_suite("expression")) {
  const models::CompiledExpression e("atan2(y, x) + x^3*exp(-y)", {"x", "y"});
  const std::array<double, 2> v{0.4, -0.2};
  std::array<double, 2> g{};
  const long before = g_news.load();
  double s = 0;
  for (int k = 0; k < 10; ++k) {
    s += e(v);
    e.gradient(v, g);
  }
  CHECK(g_news.load() == before);
  CHECK(s != 0.0);
}
