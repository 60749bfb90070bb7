target_sources(geospar_core PRIVATE bond_models.cpp contact_table.cpp disc_row_scalar.cpp disc_row_avx2.cpp disc_row_avx512.cpp pair_forces.cpp)
