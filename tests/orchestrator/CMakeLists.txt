# Test doubles live here, not in the production library: the scripted executor.
add_library(jamlab_test_doubles STATIC fake_executor.cpp)
target_include_directories(jamlab_test_doubles PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(jamlab_test_doubles PUBLIC jamlab_orch)

jamlab_add_test(orch_unit_tests LABEL orchestrator
  SOURCES test_migrations.cpp test_canonical.cpp test_study_validation.cpp test_bisection.cpp
          test_fit.cpp test_verdict.cpp test_slurm_commands.cpp test_slurm_executor.cpp
          test_statistics.cpp test_calibration_stats.cpp test_atomic_file.cpp test_contract.cpp
          test_json_fields.cpp
  LIBS jamlab_test_doubles TIMEOUT 120)
jamlab_add_test(orch_scheduler_tests LABEL orchestrator
  SOURCES test_scheduler.cpp test_branching.cpp
  LIBS jamlab_test_doubles TIMEOUT 120)
jamlab_add_test(orch_local_executor_tests LABEL orchestrator
  SOURCES test_local_executor.cpp test_spare_worker.cpp
  LIBS jamlab_test_doubles TIMEOUT 120)
add_dependencies(orch_local_executor_tests jamlab)
if(TARGET jamlab-worker)
  add_dependencies(orch_local_executor_tests jamlab-worker)
endif()
jamlab_add_test(orch_end_to_end_tests LABEL orchestrator
  SOURCES test_end_to_end.cpp test_cli.cpp test_interrupt.cpp test_doc_queries.cpp
  LIBS jamlab_test_doubles TIMEOUT 900)
# The end-to-end test runs the real binaries.
add_dependencies(orch_end_to_end_tests jamlab)
if(TARGET jamlab-worker)
  add_dependencies(orch_end_to_end_tests jamlab-worker)
endif()

# Against a real single-node Slurm: the slurm_cluster fixture starts one (tools/slurm/start-local)
# before the first test of the label and stops exactly its processes after the last; without
# Slurm (or root) the tests skip with the reason start-local wrote. One cluster, one test at
# a time (RESOURCE_LOCK), so that array throttles and job counts are the test's own.
set(JAMLAB_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm-cluster)
add_test(NAME slurm_cluster_start
  COMMAND ${CMAKE_SOURCE_DIR}/tools/slurm/start-local ${JAMLAB_SLURM_DIR} --or-skip)
add_test(NAME slurm_cluster_stop COMMAND ${CMAKE_SOURCE_DIR}/tools/slurm/stop-local ${JAMLAB_SLURM_DIR})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm
  TIMEOUT 60 RESOURCE_LOCK slurm_cluster)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm
  TIMEOUT 60 RESOURCE_LOCK slurm_cluster)
jamlab_add_test(orch_slurm_tests LABEL slurm
  SOURCES test_slurm.cpp
  LIBS jamlab_test_doubles TIMEOUT 300
  PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster)
target_compile_definitions(orch_slurm_tests PRIVATE JAMLAB_SLURM_DIR="${JAMLAB_SLURM_DIR}")
add_dependencies(orch_slurm_tests jamlab)
if(TARGET jamlab-worker)
  add_dependencies(orch_slurm_tests jamlab-worker)
endif()
