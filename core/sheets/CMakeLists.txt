target_sources(geospar_core PRIVATE sheet_store.cpp element_forces.cpp sheet_contact.cpp sheet_pairs.cpp)
