add_library(jamlab_core STATIC
  checkpoint.cpp
  compression_rate.cpp
  contact_count.cpp
  heartbeat.cpp
  initial_config.cpp
  job.cpp
  neighbour_list.cpp
  particles.cpp
  relaxation_monitor.cpp
  run_job.cpp
  scene_physics.cpp
  spatial_order.cpp
  stability_guard.cpp
  tangential_history.cpp
  thermo_log.cpp
  thread_buffers.cpp
  trajectory_dump.cpp)
jamlab_layer(jamlab_core ROOT ${PROJECT_SOURCE_DIR}/engine FOLDERS measure core)
target_link_libraries(jamlab_core PUBLIC jamlab_contract jamlab_measure nlohmann_json::nlohmann_json
  spdlog::spdlog OpenMP::OpenMP_CXX)
