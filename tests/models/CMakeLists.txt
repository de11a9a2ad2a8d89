add_executable(models_tests
  analysis/MarkovLineTest.cpp
  calibration/CalibrationTest.cpp
  cells/BroccoliPickerTest.cpp
  cells/KaleHarvesterTest.cpp
  cells/SeedlingTransplanterTest.cpp
  equipment/ArmModelTest.cpp
  equipment/ConveyorTest.cpp
  equipment/GripperHeadTest.cpp
  equipment/MotionProfileTest.cpp
  equipment/ShiftCalendarTest.cpp
  line/LineGraphTest.cpp
  line/LineTest.cpp
)
target_link_libraries(models_tests PRIVATE cropline::models GTest::gtest_main cropline_warnings)
include(GoogleTest)
gtest_discover_tests(models_tests DISCOVERY_TIMEOUT 60)
