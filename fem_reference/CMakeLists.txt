# Closed-form beam theory: plain C++, usable by every layer.
add_library(straw_beam beam/beam_theory.cpp)
target_compile_options(straw_beam PRIVATE ${STRAW_WARNINGS})

# The deal.II finite-element tube (issue: fem_reference).  Kept in few translation units:
# each deal.II source file takes 30-50 s to compile.
if(STRAW_WITH_FEM)
  add_library(straw_fem cli.cpp)
  target_link_libraries(straw_fem PUBLIC straw_case straw_beam CLI11::CLI11)
endif()
