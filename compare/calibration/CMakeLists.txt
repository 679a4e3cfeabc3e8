# Sensitivity, Box-Behnken design, regression, ANOVA, solving; drives the DEM through one adapter.
add_library(straw_calibration
  response_surface.cpp
  design_table.cpp
  design.cpp
  cli.cpp)
target_link_libraries(straw_calibration PUBLIC straw_case straw_dem CLI11::CLI11 GSL::gsl Eigen3::Eigen
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(straw_calibration PRIVATE ${STRAW_WARNINGS})
