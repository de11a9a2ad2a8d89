add_executable(cropline main.cpp)
target_link_libraries(cropline PRIVATE cropline::reports cropline::scheduling CLI11::CLI11 cropline_warnings)
