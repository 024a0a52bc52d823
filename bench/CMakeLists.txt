find_package(benchmark REQUIRED)
add_executable(jamlab-bench relax_benchmark.cpp prepared_packing.cpp core_round_trip.cpp)
target_link_libraries(jamlab-bench PRIVATE jamlab_core benchmark::benchmark)
