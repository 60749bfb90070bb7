target_sources(geospar_core PRIVATE bond_models.cpp contact_table.cpp pair_forces.cpp)
