add_executable(engine_bench EngineBench.cpp AllocationCounter.cpp)
target_link_libraries(engine_bench PRIVATE cropline_bench_models cropline::engine benchmark::benchmark
                      cropline_warnings)
add_executable(kernel_ratio KernelRatio.cpp)
target_link_libraries(kernel_ratio PRIVATE cropline_bench_models cropline_warnings)
add_executable(batch_ratio BatchRatio.cpp)
target_link_libraries(batch_ratio PRIVATE cropline::reports cropline_warnings)
add_executable(schedule_bench ScheduleBench.cpp)
target_link_libraries(schedule_bench PRIVATE cropline::scheduling benchmark::benchmark
                      cropline_warnings)
add_executable(startup_cost StartupCost.cpp)
target_link_libraries(startup_cost PRIVATE cropline_warnings)
add_executable(farm_scale FarmScale.cpp Farm.cpp)
target_link_libraries(farm_scale PRIVATE cropline_bench_models cropline::scenarios cropline_warnings)
