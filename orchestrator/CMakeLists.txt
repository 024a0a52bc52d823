include(${CMAKE_CURRENT_SOURCE_DIR}/embed_schema.cmake)
set(JAMLAB_SCHEMA_CPP ${CMAKE_BINARY_DIR}/generated/orchestrator/embedded_migrations.cpp)
jamlab_embed_schema(${JAMLAB_SCHEMA_CPP} ${CMAKE_SOURCE_DIR}/schema)

# One library per layer, lowest first (tools/check/layers): util and logic, db, store, study,
# exec, control, sched, cli. Each sees only its own folder and those below it.
function(jamlab_orch_layer name)
  cmake_parse_arguments(O "" "" "SOURCES;FOLDERS;LINK" ${ARGN})
  add_library(jamlab_orch_${name} STATIC ${O_SOURCES})
  jamlab_layer(jamlab_orch_${name} ROOT ${CMAKE_CURRENT_SOURCE_DIR} FOLDERS ${O_FOLDERS})
  target_link_libraries(jamlab_orch_${name} PUBLIC ${O_LINK})
  # Events name what they refer to with designated initializers ({.job = id}); the others are
  # meant to stay empty.
  target_compile_options(jamlab_orch_${name} PRIVATE -Wno-missing-field-initializers)
endfunction()

jamlab_orch_layer(util FOLDERS util
  SOURCES util/sha256.cpp util/canonical_json.cpp util/json_path.cpp util/clock.cpp
  LINK nlohmann_json::nlohmann_json)
target_link_libraries(jamlab_orch_util PRIVATE OpenSSL::Crypto)  # SHA-256 of jobs and binaries
jamlab_orch_layer(logic FOLDERS logic
  SOURCES logic/bisection.cpp logic/power_law_fit.cpp logic/seed_statistics.cpp
          logic/jamming_probability.cpp logic/fit_bootstrap.cpp logic/fit_quality.cpp
          logic/pooled_fit.cpp
  LINK Eigen3::Eigen nlohmann_json::nlohmann_json)
# GCC 12 warns inside its own AVX-512 intrinsics when Eigen is built with -march=native.
set_source_files_properties(logic/power_law_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
jamlab_orch_layer(db FOLDERS util logic db
  SOURCES db/db.cpp db/migrations.cpp ${JAMLAB_SCHEMA_CPP}
  LINK jamlab_orch_util SQLite::SQLite3 spdlog::spdlog)
target_include_directories(jamlab_orch_db PRIVATE ${CMAKE_BINARY_DIR}/generated)
jamlab_orch_layer(store FOLDERS util logic db store
  SOURCES store/event_log.cpp store/study_registry.cpp store/job_store.cpp
          store/result_ingest.cpp store/analysis_store.cpp store/probe_store.cpp
          store/status_queries.cpp store/job_queries.cpp store/job_retry.cpp
          store/cleanup_candidates.cpp store/report_queries.cpp store/table_export.cpp
          store/bisection_store.cpp store/scaling_store.cpp store/stage_jobs.cpp
          store/attempt_store.cpp store/study_progress.cpp
  LINK jamlab_orch_db jamlab_orch_logic jamlab_contract)
jamlab_orch_layer(study FOLDERS util logic db store study
  SOURCES study/study_parser.cpp study/slurm_settings.cpp study/job_builder.cpp
  LINK jamlab_orch_store)
jamlab_orch_layer(exec FOLDERS util logic db store study exec
  SOURCES exec/local_executor.cpp exec/spare_worker.cpp exec/spawn_in_group.cpp
          exec/dry_run_executor.cpp exec/attempt_verdict.cpp exec/worker_binary.cpp
          exec/worker_preflight.cpp exec/command_runner.cpp exec/slurm_state.cpp
          exec/slurm_commands.cpp exec/batch_script.cpp exec/slurm_executor.cpp
  LINK jamlab_orch_study Threads::Threads)
jamlab_orch_layer(control FOLDERS util logic db store study exec control
  SOURCES control/grid_controller.cpp control/bisection_controller.cpp
          control/scaling_controller.cpp control/make_controllers.cpp
          control/ensemble_analysis.cpp control/trunk_branch.cpp
  LINK jamlab_orch_exec)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
jamlab_orch_layer(sched FOLDERS util logic db store study exec control sched
  SOURCES sched/progress.cpp sched/build_info.cpp sched/scheduler.cpp
  LINK jamlab_orch_control)
target_link_libraries(jamlab_orch_sched PRIVATE jamlab_version)
target_compile_definitions(jamlab_orch_sched PRIVATE
  JAMLAB_ORCH_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
# The top layer keeps the name the tests and tools link: jamlab_orch is all of the orchestrator.
add_library(jamlab_orch STATIC
  cli/open_database.cpp cli/run_command.cpp cli/status_command.cpp cli/report_command.cpp
  cli/export_command.cpp cli/jobs_command.cpp cli/session_liveness.cpp)
jamlab_layer(jamlab_orch ROOT ${CMAKE_CURRENT_SOURCE_DIR}
  FOLDERS util logic db store study exec control sched cli)
target_link_libraries(jamlab_orch PUBLIC jamlab_orch_sched CLI11::CLI11)
target_compile_options(jamlab_orch PRIVATE -Wno-missing-field-initializers)
target_compile_definitions(jamlab_orch PRIVATE JAMLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(jamlab cli/main.cpp)
target_link_libraries(jamlab PRIVATE jamlab_orch jamlab_version)
