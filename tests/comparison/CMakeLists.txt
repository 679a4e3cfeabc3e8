straw_add_test(test_comparison_layer SOURCES test_agreement.cpp test_report.cpp
  LIBS straw_comparison straw_beam LABELS quick)

# CI agreement gate: the DEM straw with bonds mapped from the tube's E and G against the FE tube and
# Timoshenko; tolerances from the case file's [compare.tolerance].  `straw compare` exits non-zero
# when a gate fails.
if(STRAW_WITH_FEM)
add_test(NAME agreement_mapped_axis
  COMMAND straw compare ${PROJECT_SOURCE_DIR}/cases/verification/compare_mapped_axis.toml
          --out ${CMAKE_CURRENT_BINARY_DIR}/agreement_mapped_axis --quiet)
set_tests_properties(agreement_mapped_axis PROPERTIES LABELS "agreement;slow" TIMEOUT 900)
endif()

# Convergence reports as gates: the mapped axis straw extrapolated over unit height must meet the
# FE extrapolated over p, and converge at the discrete chain's second order.
if(STRAW_WITH_FEM)
add_test(NAME convergence_mapped_axis
  COMMAND straw compare ${PROJECT_SOURCE_DIR}/cases/verification/compare_convergence_axis.toml
          --out ${CMAKE_CURRENT_BINARY_DIR}/convergence_mapped_axis --quiet)
set_tests_properties(convergence_mapped_axis PROPERTIES LABELS "agreement;slow" TIMEOUT 1200)
endif()

# The mapping on the paper's own bond topology: 240 inclined sphere-sphere bonds per interface.
if(STRAW_WITH_FEM)
add_test(NAME agreement_mapped_contact
  COMMAND straw compare ${PROJECT_SOURCE_DIR}/cases/verification/compare_mapped_contact.toml
          --out ${CMAKE_CURRENT_BINARY_DIR}/agreement_mapped_contact --quiet)
set_tests_properties(agreement_mapped_contact PROPERTIES LABELS "agreement;slow" TIMEOUT 1200)
endif()
