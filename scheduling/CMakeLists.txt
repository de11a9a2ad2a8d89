add_library(cropline_scheduling
  CellSchedule.cpp
  EventGraph.cpp
  LineSchedule.cpp
  PickingOrders.cpp
  ScheduleBuilder.cpp
  WholeLine.cpp)
add_library(cropline::scheduling ALIAS cropline_scheduling)
target_link_libraries(cropline_scheduling
  PUBLIC cropline::models
  PRIVATE cropline_warnings)
