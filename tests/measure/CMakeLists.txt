jamlab_add_test(measure_tests LABEL unit
  SOURCES
    coordination_test.cpp
    force_distribution_test.cpp
    lattices.cpp
    measure_all_test.cpp
    packing_io_test.cpp
    participation_plasticity_test.cpp
    radial_distribution_test.cpp
    rigidity_test.cpp
    settings_test.cpp
    stress_test.cpp
  LIBS jamlab_measure)
