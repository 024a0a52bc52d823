# Fast checks of single pieces against analytic values and brute-force oracles.
jamlab_add_test(engine_unit_tests LABEL unit
  SOURCES
    compression_rate_test.cpp
    conservation_test.cpp
    contact_batch_test.cpp
    fast_pow_test.cpp
    force_law_test.cpp
    hertz_impact_test.cpp
    job_parse_test.cpp
    lattice_stress_test.cpp
    neighbour_list_test.cpp
    relaxation_monitor_test.cpp
    pair_kernel_oracle_test.cpp
    tangential_force_test.cpp
    threaded_step_test.cpp
  LIBS jamlab_core)

# Whole runs: conservation over many steps, checkpoints, stability, the worker binary.
jamlab_add_test(engine_physics_tests LABEL physics
  SOURCES
    energy_conservation_test.cpp
    run_job_test.cpp
    verlet_stability_test.cpp
    worker_cli_test.cpp
  LIBS jamlab_core)
add_dependencies(engine_physics_tests jamlab-worker)
