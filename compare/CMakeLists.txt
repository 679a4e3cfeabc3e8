# compare/: the layers above the models.
#  diagnosis/   recordings and mismatch diagnosis (needs beam theory only)
#  calibration/ sensitivity, Box-Behnken, regression, ANOVA, solving (drives the DEM)
#  comparison/  DEM vs FE vs beam theory, bond-to-beam mapping, reports, CI gates
#  cli/         the `straw` program
add_library(straw_diagnosis diagnosis/cli.cpp)
target_link_libraries(straw_diagnosis PUBLIC straw_case straw_beam CLI11::CLI11 GSL::gsl Eigen3::Eigen)
target_compile_options(straw_diagnosis PRIVATE ${STRAW_WARNINGS})

add_library(straw_calibration calibration/cli.cpp)
target_link_libraries(straw_calibration PUBLIC straw_case straw_dem CLI11::CLI11 GSL::gsl Eigen3::Eigen)
target_compile_options(straw_calibration PRIVATE ${STRAW_WARNINGS})

add_library(straw_comparison comparison/cli.cpp)
target_link_libraries(straw_comparison PUBLIC straw_case straw_beam straw_dem CLI11::CLI11 Eigen3::Eigen)
if(STRAW_WITH_FEM)
  target_link_libraries(straw_comparison PUBLIC straw_fem)
  target_compile_definitions(straw_comparison PUBLIC STRAW_HAVE_FEM=1)
endif()
target_compile_options(straw_comparison PRIVATE ${STRAW_WARNINGS})

add_executable(straw cli/main.cpp)
target_link_libraries(straw PRIVATE straw_comparison straw_calibration straw_diagnosis straw_dem)
if(STRAW_WITH_FEM)
  target_link_libraries(straw PRIVATE straw_fem)
  target_compile_definitions(straw PRIVATE STRAW_HAVE_FEM=1)
endif()
target_compile_options(straw PRIVATE ${STRAW_WARNINGS})
