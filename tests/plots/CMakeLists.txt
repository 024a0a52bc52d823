# tools/plot on a freshly run quickstart study (about a minute on 2 cores).
# The test script needs only a Python 3 interpreter; tools/plot runs under /usr/bin/python3
# with Debian's python3-matplotlib.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/plots: no Python 3 interpreter, plot test not added")
  return()
endif()

add_test(NAME plots_quickstart
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.py
          --bin ${CMAKE_BINARY_DIR}/bin --source ${CMAKE_SOURCE_DIR})
set_tests_properties(plots_quickstart PROPERTIES LABELS physics TIMEOUT 600)

# FIRE against damped MD on the same packings (studies/relaxation-methods.json, about 30 s).
add_test(NAME plots_relaxation_methods
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_methods.py
          --bin ${CMAKE_BINARY_DIR}/bin --source ${CMAKE_SOURCE_DIR})
set_tests_properties(plots_relaxation_methods PROPERTIES LABELS physics TIMEOUT 600)
