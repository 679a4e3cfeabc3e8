# The DEM engine and the flexible straw (issue: dem).  No deal.II in here.
add_library(straw_dem cli.cpp)
target_link_libraries(straw_dem PUBLIC straw_case straw_beam Eigen3::Eigen CLI11::CLI11 Threads::Threads)
target_compile_options(straw_dem PRIVATE ${STRAW_WARNINGS})
