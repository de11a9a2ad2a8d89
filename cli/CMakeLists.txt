add_executable(cropline main.cpp QueueDemo.cpp)
target_link_libraries(cropline PRIVATE cropline::engine CLI11::CLI11 cropline_warnings)
