# Measurements on a finished packing, and the file formats a run leaves behind.
add_library(jamlab_measure STATIC
  analyze_command.cpp
  contact_number_distribution.cpp
  coordination.cpp
  force_distribution.cpp
  gamma_law_fit.cpp
  histogram.cpp
  line_reader.cpp
  measure_all.cpp
  measure_settings.cpp
  number_text.cpp
  packing_checks.cpp
  packing_io.cpp
  participation.cpp
  plasticity.cpp
  radial_distribution.cpp
  rigidity.cpp
  stress.cpp
)
jamlab_layer(jamlab_measure ROOT ${PROJECT_SOURCE_DIR}/engine FOLDERS measure)
target_link_libraries(jamlab_measure PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  jamlab_contract)
