// One time-series column of a geospar output file, read with plain HDF5.
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace geospar::test {

inline std::vector<double> timeseries_column(const std::filesystem::path& h5, const std::string& name) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const hid_t set = H5Dopen2(file, ("/timeseries/" + name).c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  const hid_t space = H5Dget_space(set);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  REQUIRE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(file);
  return values;
}

}  // namespace geospar::test
