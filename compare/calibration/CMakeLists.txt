# Sensitivity, Box-Behnken design, regression, ANOVA, solving; drives the DEM.
add_library(straw_calibration cli.cpp)
target_link_libraries(straw_calibration PUBLIC straw_case straw_dem CLI11::CLI11 GSL::gsl Eigen3::Eigen)
target_compile_options(straw_calibration PRIVATE ${STRAW_WARNINGS})
