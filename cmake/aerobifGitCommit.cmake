# Writes the git commit of the source tree into a C++ file, at every build (tools/CMakeLists.txt):
#   cmake -DSOURCE_DIR=... -DOUTPUT=.../build_commit.cpp -P cmake/aerobifGitCommit.cmake
# "5bd56e8005ab", with "-dirty" when tracked files differ from that commit; "unknown" outside git
# (a release tarball) or without git. The file is rewritten only when the text changes, so an
# unchanged commit rebuilds nothing.
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")  # .git is a file in a worktree, a directory otherwise
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE head RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND head)
    set(commit "${head}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" diff --quiet HEAD --
                    RESULT_VARIABLE dirty OUTPUT_QUIET ERROR_QUIET)
    if(dirty EQUAL 1)
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
file(CONFIGURE OUTPUT "${OUTPUT}" CONTENT [[
// Written by cmake/aerobifGitCommit.cmake at build time: the source tree's git commit.
namespace aerobif::build_info {
extern const char* const git_commit;
const char* const git_commit = "@commit@";
}  // namespace aerobif::build_info
]] @ONLY)
