target_sources(geospar_io PRIVATE output_file.cpp system_snapshot.cpp xdmf_writer.cpp timeseries_csv.cpp)
