add_library(cropline_models
  analysis/MarkovLine.cpp
  equipment/Conveyor.cpp
  equipment/EmpiricalArm.cpp
  equipment/Gantry.cpp
  equipment/GripperHead.cpp
  equipment/JointArm.cpp
  equipment/MotionProfile.cpp
  equipment/ShiftCalendar.cpp
  equipment/Sink.cpp
  equipment/Source.cpp
  equipment/Station.cpp
  equipment/ToolSpeedArm.cpp
  line/Line.cpp
  line/LineGraph.cpp
)
add_library(cropline::models ALIAS cropline_models)
target_link_libraries(cropline_models
  PUBLIC cropline::engine Eigen3::Eigen
  PRIVATE cropline_warnings)
