include(${CMAKE_CURRENT_SOURCE_DIR}/embed_schema.cmake)
set(JAMLAB_SCHEMA_CPP ${CMAKE_BINARY_DIR}/generated/orchestrator/embedded_migrations.cpp)
jamlab_embed_schema(${JAMLAB_SCHEMA_CPP} ${CMAKE_SOURCE_DIR}/schema)

add_library(jamlab_orch STATIC
  db/db.cpp
  db/migrations.cpp
  ${JAMLAB_SCHEMA_CPP}
  util/sha256.cpp
  util/canonical_json.cpp
  util/json_path.cpp
  util/clock.cpp
  study/study_parser.cpp
  study/slurm_settings.cpp
  study/job_builder.cpp
  logic/bisection.cpp
  logic/power_law_fit.cpp
  logic/seed_statistics.cpp
  logic/jamming_probability.cpp
  logic/fit_bootstrap.cpp
  logic/fit_quality.cpp
  exec/local_executor.cpp
  exec/spare_worker.cpp
  exec/spawn_in_group.cpp
  exec/dry_run_executor.cpp
  exec/attempt_verdict.cpp
  exec/worker_binary.cpp
  exec/worker_preflight.cpp
  exec/command_runner.cpp
  exec/slurm_state.cpp
  exec/slurm_commands.cpp
  exec/batch_script.cpp
  exec/slurm_executor.cpp
  store/event_log.cpp
  store/study_registry.cpp
  store/job_store.cpp
  store/result_ingest.cpp
  store/analysis_store.cpp
  control/grid_controller.cpp
  control/bisection_controller.cpp
  control/scaling_controller.cpp
  control/make_controllers.cpp
  control/ensemble_analysis.cpp
  sched/progress.cpp
  sched/build_info.cpp
  sched/scheduler.cpp
  cli/open_database.cpp
  cli/run_command.cpp
  cli/status_command.cpp
  cli/report_command.cpp
  cli/export_command.cpp
  cli/jobs_command.cpp
)
target_include_directories(jamlab_orch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jamlab_orch PUBLIC SQLite::SQLite3 Eigen3::Eigen nlohmann_json::nlohmann_json
  spdlog::spdlog CLI11::CLI11 Threads::Threads jamlab_contract
  PRIVATE OpenSSL::Crypto)  # SHA-256 of jobs, studies and worker binaries
# Events name what they refer to with designated initializers ({.job = id}); the others are
# meant to stay empty.
target_compile_options(jamlab_orch PRIVATE -Wno-missing-field-initializers)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
target_compile_definitions(jamlab_orch PRIVATE
  JAMLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  JAMLAB_ORCH_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")

# GCC 12 warns inside its own AVX-512 intrinsics when Eigen is built with -march=native.
set_source_files_properties(logic/power_law_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

add_executable(jamlab cli/main.cpp)
target_link_libraries(jamlab PRIVATE jamlab_orch)
target_include_directories(jamlab PRIVATE ${CMAKE_BINARY_DIR}/generated)
