add_cropline_test(models_tests
  SOURCES
    analysis/MarkovLineTest.cpp
    calibration/CalibrationSetTest.cpp
    calibration/CalibrationTest.cpp
    calibration/TrialSchemaTest.cpp
    presets/BroccoliPickerTest.cpp
    presets/KaleHarvesterTest.cpp
    presets/SeedlingTransplanterTest.cpp
    cells/WorkcellLoopsTest.cpp
    cells/WorkcellPlanTest.cpp
    cells/WorkcellStepTablesTest.cpp
    cells/WorkcellTest.cpp
    equipment/ArmModelTest.cpp
    equipment/ConveyorTest.cpp
    equipment/GripperHeadTest.cpp
    equipment/IntervalMeterTest.cpp
    equipment/MotionProfileTest.cpp
    equipment/ShiftCalendarTest.cpp
    line/KpiVocabularyTest.cpp
    line/LineGraphTest.cpp
    line/LineTest.cpp
  LIBRARIES cropline::models)
# Its own binary: it replaces operator new to count allocations.
add_cropline_test(allocation_tests SOURCES allocation/AllocationTest.cpp
                  LIBRARIES cropline::scenarios)
