// The one checking wrapper for HDF5 return codes, and the RAII owner of HDF5 ids.
#pragma once

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace geospar::io {

// HDF5 signals failure with a negative herr_t, hid_t or htri_t. Returns `code` unchanged,
// or throws std::runtime_error("HDF5 call `what` failed") (HDF5 prints its own error stack).
template <class Code>
Code h5_check(Code code, const char* what) {
  if (code < 0) throw std::runtime_error(std::string("HDF5 call `") + what + "` failed");
  return code;
}

// Owns one HDF5 id and releases it with the close function of its kind (H5Fclose,
// H5Dclose, H5Sclose, ...). Never wrap predefined ids such as H5T_NATIVE_DOUBLE.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);

  H5Id() = default;
  H5Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~H5Id() { reset(); }
  H5Id(H5Id&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  H5Id& operator=(H5Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

  // Closes now and checks the result; the destructor closes too but cannot report failure.
  void close(const char* what) {
    if (id_ >= 0) h5_check(closer_(std::exchange(id_, H5I_INVALID_HID)), what);
  }

 private:
  void reset() noexcept {
    if (id_ >= 0) closer_(std::exchange(id_, H5I_INVALID_HID));
  }

  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

}  // namespace geospar::io

// GEOSPAR_H5(H5Dwrite(...)) checks the call and names it on failure.
#define GEOSPAR_H5(call) ::geospar::io::h5_check((call), #call)
