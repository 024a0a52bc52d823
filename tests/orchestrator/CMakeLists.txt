jamlab_add_test(orch_unit_tests LABEL orchestrator
  SOURCES test_migrations.cpp test_canonical.cpp test_study_validation.cpp test_bisection.cpp
          test_fit.cpp test_verdict.cpp test_slurm_commands.cpp test_slurm_executor.cpp
  LIBS jamlab_orch TIMEOUT 120)
jamlab_add_test(orch_scheduler_tests LABEL orchestrator
  SOURCES test_scheduler.cpp test_branching.cpp
  LIBS jamlab_orch TIMEOUT 120)
jamlab_add_test(orch_local_executor_tests LABEL orchestrator
  SOURCES test_local_executor.cpp
  LIBS jamlab_orch TIMEOUT 120)
add_dependencies(orch_local_executor_tests jamlab)
jamlab_add_test(orch_end_to_end_tests LABEL orchestrator
  SOURCES test_end_to_end.cpp
  LIBS jamlab_orch TIMEOUT 900)
# The end-to-end test runs the real binaries.
add_dependencies(orch_end_to_end_tests jamlab)
if(TARGET jamlab-worker)
  add_dependencies(orch_end_to_end_tests jamlab-worker)
endif()
