// A test case that cannot run in this build (e.g. the MPI tests without MPI) says so with
//
//   if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");
//
// It prints the reason; when every test case of the run skipped (as when ctest runs one case), the
// executable exits with kSkipReturnCode, which tests/CMakeLists.txt gives ctest as SKIP_RETURN_CODE,
// so ctest reports "Skipped" instead of "Passed". Implemented in tests/test_main.cpp.
#pragma once

#include <string>

namespace aerobif_test {

/// Exit code of a test executable whose every test case skipped (ctest SKIP_RETURN_CODE).
inline constexpr int kSkipReturnCode = 77;

/// Marks the running test case skipped and prints why; the test case should return right after.
void skip(const std::string& reason);

}  // namespace aerobif_test
