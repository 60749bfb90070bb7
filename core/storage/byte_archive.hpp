// A byte stream of a state, to save it and read it back bit for bit (checkpoints):
// plain data in native layout, vectors and strings with their
// length first. The reader checks every length against what is left and throws
// ArchiveError instead of reading past the end (a damaged or foreign stream).
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace geospar::core {

// A value stored as its bytes: plain data with no resources (Eigen's fixed-size
// vectors are standard layout without being trivially copyable).
template <class T>
inline constexpr bool bytewise = std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T>;

class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(bytewise<T>, "put: plain data");
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& values) {
    static_assert(bytewise<T>, "put: a vector of plain data");
    put(static_cast<std::uint64_t>(values.size()));
    const auto* p = reinterpret_cast<const char*>(values.data());
    bytes_.insert(bytes_.end(), p, p + values.size() * sizeof(T));
  }
  void put(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    bytes_.insert(bytes_.end(), text.begin(), text.end());
  }
  template <class T>
  void put(const std::optional<T>& value) {
    put(static_cast<std::uint8_t>(value.has_value()));
    if (value) put(*value);
  }

  void append(const std::vector<char>& raw) { bytes_.insert(bytes_.end(), raw.begin(), raw.end()); }

  const std::vector<char>& bytes() const { return bytes_; }
  std::vector<char> take() { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
};

class ByteReader {
 public:
  // `what` names the stream in errors ("checkpoint state piece 1").
  ByteReader(const std::vector<char>& bytes, std::string what) : bytes_(&bytes), what_(std::move(what)) {}

  template <class T>
  T get() {
    static_assert(bytewise<T>, "get: plain data");
    T value{};
    std::memcpy(static_cast<void*>(&value), take(sizeof(T)), sizeof(T));
    return value;
  }
  template <class T>
  void get(T& value) {
    value = get<T>();
  }
  template <class T>
  void get(std::vector<T>& values) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left() / (sizeof(T) > 0 ? sizeof(T) : 1)) fail("a vector longer than the stream");
    values.resize(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(static_cast<void*>(values.data()), take(n * sizeof(T)), n * sizeof(T));
  }
  void get(std::string& text) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left()) fail("a string longer than the stream");
    const char* p = take(n);
    text.assign(p, p + n);
  }
  template <class T>
  void get(std::optional<T>& value) {
    if (get<std::uint8_t>() != 0) {
      T v;
      get(v);
      value = v;
    } else {
      value.reset();
    }
  }

  std::size_t left() const { return bytes_->size() - at_; }
  // The stream must be read to its end: a shorter or longer one is another layout.
  void expect_end() const {
    if (left() != 0) fail(std::to_string(left()) + " bytes left over");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw ArchiveError(what_ + ": " + why + " (the file is damaged or of another layout)");
  }

 private:
  const char* take(std::size_t n) {
    if (n > left()) fail("ends early");
    const char* p = bytes_->data() + at_;
    at_ += n;
    return p;
  }
  const std::vector<char>* bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace geospar::core
