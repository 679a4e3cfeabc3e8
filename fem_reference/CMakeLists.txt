# Closed-form beam theory: plain C++, usable by every layer.
add_library(straw_beam beam/beam_theory.cpp)
target_compile_options(straw_beam PRIVATE ${STRAW_WARNINGS})

# The deal.II finite-element tube (issue: fem_reference).
if(STRAW_WITH_FEM)
  # Every deal.II translation unit, and nothing else: each takes 30-50 s to compile.  deal.II's
  # flags (C++17 among them) stay on this target: DEAL_II_SETUP_TARGET makes them PUBLIC, so the
  # interface options are cleared again; dependents see only the C++17-clean public headers.
  add_library(straw_fem_dealii STATIC tube/tube_bending.cpp beam/timoshenko_fe.cpp)
  DEAL_II_SETUP_TARGET(straw_fem_dealii)
  target_link_libraries(straw_fem_dealii straw_case straw_beam)  # plain signature, as the macro
  set_target_properties(straw_fem_dealii PROPERTIES CXX_STANDARD 17 INTERFACE_COMPILE_OPTIONS "")
  # deal.II's flags carry -g: without debug info the objects are ~10x smaller and link in seconds;
  # gold (as deal.II itself uses) links the executables that pull in deal.II much faster than bfd.
  target_compile_options(straw_fem_dealii PRIVATE -g0)
  target_link_options(straw_fem_dealii INTERFACE -fuse-ld=gold)

  # Case reading, results, convergence studies and the CLI: plain C++20, no deal.II headers.
  add_library(straw_fem cli.cpp tube/tube_case.cpp tube_convergence.cpp)
  target_link_libraries(straw_fem PUBLIC straw_case straw_beam straw_fem_dealii CLI11::CLI11
                        Eigen3::Eigen)
  target_compile_options(straw_fem PRIVATE ${STRAW_WARNINGS})
endif()
