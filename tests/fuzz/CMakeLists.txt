# Seeded random-mutation fuzz tests of every parser of untrusted input (jobs, measure blocks,
# final.extxyz, contacts.csv, checkpoints). Fixed seeds: every run executes the same inputs.
jamlab_add_test(fuzz_tests LABEL reliability
  SOURCES
    fuzz_util.cpp
    job_fuzz_test.cpp
    job_finding_test.cpp
    packing_io_fuzz_test.cpp
    checkpoint_fuzz_test.cpp
  LIBS jamlab_core)
# The study parser (the orchestrator's untrusted input), same seeded style.
jamlab_add_test(study_fuzz_tests LABEL reliability
  SOURCES fuzz_util.cpp study_fuzz_test.cpp
  LIBS jamlab_orch jamlab_core)
