target_sources(geospar_core PRIVATE body_store.cpp disc_store.cpp rigid_layout.cpp)
