# Writes generated/jamlab/version.hpp at every build, not only at configure time: a stamp
# taken when cmake last configured names a commit the binaries no longer are, and every
# result file and database records it as the worker's provenance. configure_file leaves the
# header untouched while the commit is the same, so an unchanged tree rebuilds nothing.
#
# Run as: cmake -DSOURCE_DIR=... -DOUTPUT=... -DPROJECT_VERSION=... -DCMAKE_CXX_COMPILER_ID=...
#               -DCMAKE_CXX_COMPILER_VERSION=... -DCMAKE_BUILD_TYPE=... -P JamlabVersion.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE JAMLAB_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT JAMLAB_GIT_COMMIT)
  set(JAMLAB_GIT_COMMIT "unknown")
else()
  # Uncommitted changes to tracked files make the binary something no commit holds; say so,
  # as git describe --dirty does, so a result is never credited to a commit it was not.
  # git status, unlike diff-index, refreshes the index first, so a file touched but not changed
  # does not count.
  execute_process(COMMAND git status --porcelain --untracked-files=no
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE JAMLAB_GIT_CHANGES ERROR_QUIET)
  if(NOT JAMLAB_GIT_CHANGES STREQUAL "")
    string(APPEND JAMLAB_GIT_COMMIT "-dirty")
  endif()
endif()
configure_file(${SOURCE_DIR}/cmake/version.hpp.in ${OUTPUT} @ONLY)
