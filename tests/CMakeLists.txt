add_subdirectory(engine)
add_subdirectory(measure)
add_subdirectory(orchestrator)
add_subdirectory(fuzz)
add_subdirectory(reliability)
add_subdirectory(plots)
add_subdirectory(studies)

# No include climbs a layer beyond the listed debt (tools/check/layers, issue 20).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME layers_include_graph
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check/layers --source ${CMAKE_SOURCE_DIR})
  set_tests_properties(layers_include_graph PROPERTIES LABELS unit TIMEOUT 60)
endif()
# The same graph, enforced by the build: each layer compiles against its own view.
add_test(NAME layers_views_refuse_upward_includes
  COMMAND ${CMAKE_SOURCE_DIR}/tests/layers/check_views.sh ${CMAKE_CXX_COMPILER}
          ${CMAKE_BINARY_DIR}/layers)
set_tests_properties(layers_views_refuse_upward_includes PROPERTIES LABELS unit TIMEOUT 120)
# The binaries name the commit they were built from (cmake/JamlabVersion.cmake).
add_test(NAME build_version_stamp_is_the_tree_commit
  COMMAND ${CMAKE_SOURCE_DIR}/tests/version/check_version_stamp.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR})
set_tests_properties(build_version_stamp_is_the_tree_commit PROPERTIES LABELS unit TIMEOUT 60
  SKIP_RETURN_CODE 77)
