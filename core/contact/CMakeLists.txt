target_sources(geospar_core PRIVATE bond_models.cpp contact_table.cpp disc_row_kernels.cpp pair_forces.cpp)
