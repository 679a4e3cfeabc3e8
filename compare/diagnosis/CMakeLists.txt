# Recordings and mismatch diagnosis (beam theory; the DEM route through dem/bending_run.h).
add_library(straw_diagnosis
  recording.cpp series.cpp model.cpp fit.cpp diagnose.cpp report.cpp synth.cpp evaluate.cpp engine.cpp engine_synth.cpp cli.cpp)
target_link_libraries(straw_diagnosis PUBLIC straw_case straw_beam straw_dem CLI11::CLI11 GSL::gsl Eigen3::Eigen Threads::Threads)
target_compile_options(straw_diagnosis PRIVATE ${STRAW_WARNINGS})
