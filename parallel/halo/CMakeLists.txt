target_sources(geospar_parallel PRIVATE halo_exchange.cpp sheet_halo.cpp)
