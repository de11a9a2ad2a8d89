add_library(cropline_models
  analysis/MarkovLine.cpp
  equipment/Gantry.cpp
  equipment/MotionProfile.cpp
  equipment/Sink.cpp
  equipment/Source.cpp
  equipment/Station.cpp
  line/Line.cpp
  line/LineGraph.cpp
)
add_library(cropline::models ALIAS cropline_models)
target_link_libraries(cropline_models
  PUBLIC cropline::engine Eigen3::Eigen
  PRIVATE cropline_warnings)
