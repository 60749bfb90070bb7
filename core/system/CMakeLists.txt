target_sources(geospar_core PRIVATE system_state.cpp engine.cpp serial_domain.cpp)
