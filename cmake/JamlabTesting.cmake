# jamlab_add_test(NAME LABEL <label> SOURCES ... [LIBS ...] [TIMEOUT s] [PROPERTIES k v ...])
# One GoogleTest executable per call; every test case is registered in ctest with the label,
# so `ctest -L physics` (or unit, orchestrator, reliability, slurm) runs one part alone.
function(jamlab_add_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/*.hpp
  # Where the binaries and the sources are, for tests that run executables or read studies
  # (gtest_discover_tests cannot pass a list of environment variables, so these are compiled in).
  target_compile_definitions(${name} PRIVATE JAMLAB_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    JAMLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} ${T_PROPERTIES}
    ENVIRONMENT "JAMLAB_BIN=${CMAKE_BINARY_DIR}/bin"
    DISCOVERY_TIMEOUT 60)
endfunction()
