straw_add_test(test_calibration_statistics
  SOURCES test_response_surface.cpp test_design.cpp test_solve.cpp
  LIBS straw_calibration LABELS quick)

# The sweep test kills a helper process running a sweep (SIGKILL) and resumes it.
add_executable(calibration_sweep_helper sweep_helper.cpp)
target_link_libraries(calibration_sweep_helper PRIVATE straw_calibration)
straw_add_test(test_calibration_sweep SOURCES test_sweep.cpp LIBS straw_calibration LABELS quick)
add_dependencies(test_calibration_sweep calibration_sweep_helper)
target_compile_definitions(test_calibration_sweep PRIVATE SWEEP_HELPER="$<TARGET_FILE:calibration_sweep_helper>")
straw_add_test(test_calibration_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS quick)
straw_add_test(test_calibration_dem_adapter SOURCES test_dem_adapter.cpp LIBS straw_calibration straw_dem LABELS slow)
straw_add_test(test_calibration_jobs_determinism SOURCES test_jobs_determinism.cpp LIBS nlohmann_json::nlohmann_json LABELS slow)
