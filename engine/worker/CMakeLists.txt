add_library(jamlab_worker_lib STATIC result_file.cpp spare.cpp)
jamlab_layer(jamlab_worker_lib ROOT ${PROJECT_SOURCE_DIR}/engine FOLDERS measure core worker)
target_link_libraries(jamlab_worker_lib PUBLIC jamlab_core PRIVATE jamlab_version)

add_executable(jamlab-worker main.cpp)
target_link_libraries(jamlab-worker PRIVATE jamlab_worker_lib jamlab_version CLI11::CLI11)
