add_subdirectory(engine)
add_subdirectory(measure)
add_subdirectory(orchestrator)
add_subdirectory(fuzz)
