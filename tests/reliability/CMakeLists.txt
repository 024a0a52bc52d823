# Reliability suite (label reliability): jamlab under SIGKILL, faulty workers, storage faults,
# concurrent readers, numerical blow-ups, bad input. The fast part runs in tools/test;
# JAMLAB_RELIABILITY_LONG=1 makes it the long part (docs/reliability.md).
jamlab_add_test(reliability_tests LABEL reliability
  SOURCES kill_test.cpp worker_faults_test.cpp storage_test.cpp numerical_test.cpp
          invalid_input_test.cpp
  LIBS jamlab_orch jamlab_core SQLite::SQLite3 TIMEOUT 900)
add_dependencies(reliability_tests jamlab)
if(TARGET jamlab-worker)
  add_dependencies(reliability_tests jamlab-worker)
endif()
