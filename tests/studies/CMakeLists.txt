# Whole studies of the paper, run by the real binaries. Label `slow`: tools/test leaves them
# out unless JAMLAB_SLOW_TESTS=1 (tens of minutes on 2 cores).
jamlab_add_test(paper_study_tests LABEL slow
  SOURCES emulsion_small_test.cpp
  LIBS jamlab_orch TIMEOUT 5400)
add_dependencies(paper_study_tests jamlab jamlab-worker)
