// Scalar and string attributes of HDF5 objects, written and read back (every call
// checked through GEOSPAR_H5).
#pragma once

#include <hdf5.h>

#include <string>

#include "io/output/h5_check.hpp"

namespace geospar::io {

// Fixed-length, null-terminated UTF-8 string type holding `length` bytes of text.
inline H5Id string_type(std::size_t length) {
  H5Id type{GEOSPAR_H5(H5Tcopy(H5T_C_S1)), H5Tclose};
  GEOSPAR_H5(H5Tset_size(type.get(), length + 1));
  GEOSPAR_H5(H5Tset_strpad(type.get(), H5T_STR_NULLTERM));
  GEOSPAR_H5(H5Tset_cset(type.get(), H5T_CSET_UTF8));
  return type;
}

inline void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  H5Id type = string_type(value.size());
  H5Id space{GEOSPAR_H5(H5Screate(H5S_SCALAR)), H5Sclose};
  H5Id attribute{GEOSPAR_H5(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT)),
                 H5Aclose};
  GEOSPAR_H5(H5Awrite(attribute.get(), type.get(), value.c_str()));
}

template <class T>
void write_scalar_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type, T value) {
  H5Id space{GEOSPAR_H5(H5Screate(H5S_SCALAR)), H5Sclose};
  H5Id attribute{GEOSPAR_H5(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT)), H5Aclose};
  GEOSPAR_H5(H5Awrite(attribute.get(), memory_type, &value));
}

// A fixed-length string attribute as written above. Throws std::runtime_error when
// it is missing or not a string.
inline std::string read_string_attribute(hid_t object, const std::string& name) {
  if (GEOSPAR_H5(H5Aexists(object, name.c_str())) <= 0) throw std::runtime_error("no attribute '" + name + "'");
  H5Id attribute{GEOSPAR_H5(H5Aopen(object, name.c_str(), H5P_DEFAULT)), H5Aclose};
  H5Id type{GEOSPAR_H5(H5Aget_type(attribute.get())), H5Tclose};
  if (H5Tget_class(type.get()) != H5T_STRING || GEOSPAR_H5(H5Tis_variable_str(type.get())) > 0)
    throw std::runtime_error("attribute '" + name + "' is not a fixed-length string");
  std::string text(H5Tget_size(type.get()), '\0');
  GEOSPAR_H5(H5Aread(attribute.get(), type.get(), text.data()));
  text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
  return text;
}

template <class T>
T read_scalar_attribute(hid_t object, const char* name, hid_t memory_type) {
  if (GEOSPAR_H5(H5Aexists(object, name)) <= 0) throw std::runtime_error(std::string("no attribute '") + name + "'");
  H5Id attribute{GEOSPAR_H5(H5Aopen(object, name, H5P_DEFAULT)), H5Aclose};
  T value{};
  GEOSPAR_H5(H5Aread(attribute.get(), memory_type, &value));
  return value;
}

}  // namespace geospar::io
