// doctest main of every test executable: doctest's own, plus the skip report of tests/skip.hpp (exit
// kSkipReturnCode when every test case that ran skipped, so that ctest shows it as skipped), and a
// failure when a -tc filter matches no test case (a ctest entry whose test case was renamed). Each run
// gets its own temporary directory (TMPDIR=<TMPDIR or /tmp>/aerobif-tests-<pid>, inherited by the
// aerobif and mpiexec it starts): the tests' fixed scratch names ("aerobif-test-mpi-lusgs", ...) no
// longer collide between test cases run in parallel or between developers sharing a machine. It is
// removed when the run passes and kept (and named on stderr) when it fails.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "tests/skip.hpp"

namespace {

std::set<std::string> g_skipped;  ///< names of the test cases that called skip()
unsigned g_run = 0;               ///< test cases that passed the filters (from the listener)
std::string g_current;            ///< the running test case

/// Follows the running test case and counts the test cases run; everything else is left to the console reporter.
struct RunCounter : doctest::IReporter {
  explicit RunCounter(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats& s) override { g_run = s.numTestCasesPassingFilters; }
  void test_case_start(const doctest::TestCaseData& tc) override { g_current = tc.m_name; }
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};
REGISTER_LISTENER("aerobif-run-counter", 1, RunCounter);

}  // namespace

namespace aerobif_test {

void skip(const std::string& reason) {
  MESSAGE("skipped: " << reason);
  g_skipped.insert(g_current);
}

}  // namespace aerobif_test

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("aerobif-tests-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  ::setenv("TMPDIR", tmp.c_str(), 1);
  doctest::Context context(argc, argv);
  const int rc = context.run();
  if (rc != 0) std::fprintf(stderr, "test_main: temporary files kept in %s\n", tmp.c_str());
  else fs::remove_all(tmp);
  if (context.shouldExit()) return rc;  // --list-test-cases, --help, ...
  // A ctest entry names its test case (-tc=NAME): if the name matches none (renamed, mistyped), doctest
  // would run nothing and pass; fail instead.
  bool named = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    named = named || a.rfind("-tc=", 0) == 0 || a.rfind("--test-case=", 0) == 0;
  }
  if (named && g_run == 0) {
    std::fprintf(stderr, "test_main: no test case matches the -tc filter\n");
    return EXIT_FAILURE;
  }
  if (rc == 0 && g_run > 0 && g_skipped.size() == g_run) return aerobif_test::kSkipReturnCode;
  return rc;
}
