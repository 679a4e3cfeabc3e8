straw_add_test(test_comparison_layer SOURCES test_bond_beam_mapping.cpp test_agreement.cpp test_report.cpp
  LIBS straw_comparison straw_beam LABELS quick)
