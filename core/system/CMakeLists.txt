target_sources(geospar_core PRIVATE system_state.cpp engine.cpp state_archive.cpp serial_domain.cpp)
