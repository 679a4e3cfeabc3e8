straw_add_test(test_bond_beam_mapping SOURCES test_bond_beam_mapping.cpp
  LIBS straw_comparison straw_beam LABELS quick)
