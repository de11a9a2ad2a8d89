add_executable(engine_bench EngineBench.cpp AllocationCounter.cpp)
target_link_libraries(engine_bench PRIVATE cropline::engine benchmark::benchmark cropline_warnings)
