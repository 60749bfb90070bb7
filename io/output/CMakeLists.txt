target_sources(geospar_io PRIVATE output_file.cpp series_columns.cpp system_snapshot.cpp xdmf_writer.cpp timeseries_csv.cpp)
