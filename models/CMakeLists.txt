# The papers' tables are compiled in (see calibration/EmbeddedData.hpp).
file(GLOB CROPLINE_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/*.csv)
set(CROPLINE_EMBEDDED_FILES "")
foreach(data_file ${CROPLINE_DATA_FILES})
  file(READ ${data_file} data_text)
  get_filename_component(data_name ${data_file} NAME)
  string(APPEND CROPLINE_EMBEDDED_FILES "    {\"${data_name}\", R\"cropline_csv(${data_text})cropline_csv\"},\n")
endforeach()
configure_file(calibration/EmbeddedData.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedData.cpp @ONLY)

add_library(cropline_models
  ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedData.cpp
  analysis/MarkovLine.cpp
  calibration/AssumptionLedger.cpp
  calibration/BinomialInterval.cpp
  calibration/BroccoliCalibration.cpp
  calibration/CalibrationReport.cpp
  calibration/CalibrationSet.cpp
  calibration/CsvTable.cpp
  calibration/KaleCalibration.cpp
  calibration/ReplicationParameters.cpp
  calibration/SeedlingCalibration.cpp
  calibration/TrialData.cpp
  calibration/TrialSchema.cpp
  cells/CropCell.cpp
  cells/Workcell.cpp
  cells/WorkcellLoops.cpp
  cells/WorkcellPlan.cpp
  cells/WorkcellStepTables.cpp
  crops/BroccoliCrop.cpp
  crops/KaleCrop.cpp
  crops/SeedlingCrop.cpp
  equipment/AttributeDraw.cpp
  equipment/BreakdownSpec.cpp
  equipment/Buffer.cpp
  equipment/Conveyor.cpp
  equipment/EmpiricalArm.cpp
  equipment/IntervalMeter.cpp
  equipment/Gantry.cpp
  equipment/GripperHead.cpp
  equipment/JointArm.cpp
  equipment/MotionProfile.cpp
  equipment/ShiftCalendar.cpp
  equipment/Sink.cpp
  equipment/Source.cpp
  equipment/Station.cpp
  equipment/ToolSpeedArm.cpp
  line/ComponentKinds.cpp
  line/CrewCalendar.cpp
  line/ItemAttributes.cpp
  line/KpiVocabulary.cpp
  line/Line.cpp
  line/LineGraph.cpp
  line/Outlet.cpp
  line/MergeRules.cpp
  line/RouteRules.cpp
  presets/BroccoliPicker.cpp
  presets/KaleHarvester.cpp
  presets/Presets.cpp
  presets/SeedlingTransplanter.cpp
)
add_library(cropline::models ALIAS cropline_models)
cropline_hot_path(cropline_models)
target_link_libraries(cropline_models
  PUBLIC cropline::engine Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE cropline_warnings)
