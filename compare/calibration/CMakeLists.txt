# Sensitivity, Box-Behnken design, regression, ANOVA, solving; drives the DEM through one adapter
# (dem_adapter.cpp).
add_library(straw_calibration
  response_surface.cpp
  design_table.cpp
  design.cpp
  sweep.cpp
  run_models.cpp
  dem_adapter.cpp
  modulus_reading.cpp
  solve.cpp
  pipeline.cpp
  cli.cpp)
target_link_libraries(straw_calibration PUBLIC straw_case straw_dem CLI11::CLI11 GSL::gsl Eigen3::Eigen
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(straw_calibration PRIVATE ${STRAW_WARNINGS})

# Sweeps over MPI ranks (mpirun -np N straw bbd ...) when an MPI library is installed (deal.II pulls
# in OpenMPI); otherwise sweeps use threads only.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(straw_calibration PRIVATE MPI::MPI_CXX)
  target_compile_definitions(straw_calibration PRIVATE STRAW_CALIBRATION_MPI=1)
endif()
