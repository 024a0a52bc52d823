# What the worker and the orchestrator must agree on, linked by both (issue 20): for now the
# one way a file is written that the other side trusts.
add_library(jamlab_contract STATIC atomic_file.cpp)
target_include_directories(jamlab_contract PUBLIC ${PROJECT_SOURCE_DIR})
