add_library(cropline_engine
  Condition.cpp
  ConfidenceInterval.cpp
  InputUncertainty.cpp
  KimNelson.cpp
  Mser.cpp
  Container.cpp
  Distribution.cpp
  Event.cpp
  detail/FmtLibrary.cpp
  detail/Arena.cpp
  Process.cpp
  Quantiles.cpp
  RandomStream.cpp
  Resource.cpp
  Simulation.cpp
  Time.cpp
)
add_library(cropline::engine ALIAS cropline_engine)
cropline_hot_path(cropline_engine)
target_include_directories(cropline_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cropline_engine
  PUBLIC cropline_fmt pcg Boost::headers
  PRIVATE cropline_warnings)
target_compile_features(cropline_engine PUBLIC cxx_std_20)
if(CROPLINE_DEBUG_CHECKS)
  target_compile_definitions(cropline_engine PUBLIC CROPLINE_DEBUG_CHECKS=1)
endif()
