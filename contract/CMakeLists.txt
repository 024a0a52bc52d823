# What the worker and the orchestrator must agree on, linked by both: the words of job.json
# and result.json as enums, the result file with its validation and its database columns, the
# one reader of JSON input with its error paths, and
# the one way a file is written that the other side trusts.
add_library(jamlab_contract STATIC atomic_file.cpp json_fields.cpp worker_result.cpp)
target_include_directories(jamlab_contract PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamlab_contract PUBLIC nlohmann_json::nlohmann_json)
