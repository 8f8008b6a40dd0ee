// CDR (OMG Common Data Representation, as ROS 2's rmw serialises messages):
// a 4-byte encapsulation header (0x00 0x01 = little endian, 0x00 0x00 = big
// endian, then two option bytes), then the fields in order, each primitive
// aligned to its size (8 at most) counted from the end of the header; a string
// is a uint32 length that includes the terminating NUL, then its bytes (a length
// of 0, which some writers use for "", is read as ""); a
// fixed-size array is its elements; a bool is one byte.
//
// CdrReader and CdrWriter are "archives": `a(field)` reads or writes one field,
// and a message struct lists its fields once in `Fields(a, msg)`
// (ros2_messages.hpp), which serves both directions.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace kestrel::rosbag2 {

template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

class CdrReader {
 public:
  /// `data` holds the encapsulation header and the payload; throws std::runtime_error when the
  /// header is missing or names a representation other than plain CDR.
  CdrReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    if (size < 4) throw std::runtime_error("the message has " + std::to_string(size) + " bytes, fewer than CDR's 4-byte header");
    if (data[0] != 0 || data[1] > 1)
      throw std::runtime_error("the message is not plain CDR (encapsulation kind 0x" + Hex(data[0]) + Hex(data[1]) +
                               "; expected 0x0001 little endian or 0x0000 big endian)");
    little_ = data[1] == 1;
    pos_ = 4;
  }

  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t b = 0;
      Primitive(b);
      v = b != 0;
    } else if constexpr (std::is_arithmetic_v<T>) {
      Primitive(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      std::uint32_t n = 0;
      Primitive(n);
      if (n == 0) {  // not what rmw writes (it always counts the NUL), but other writers do: ""
        v.clear();
        return;
      }
      Need(n, "a string");
      if (data_[pos_ + n - 1] != 0) throw std::runtime_error("a string at byte " + std::to_string(pos_) + " does not end with a NUL");
      v.assign(reinterpret_cast<const char*>(data_ + pos_), n - 1);
      pos_ += n;
    } else if constexpr (IsStdArray<T>::value) {
      for (auto& x : v) (*this)(x);
    } else {
      Fields(*this, v);
    }
  }

  std::size_t position() const { return pos_; }

 private:
  static std::string Hex(std::uint8_t b) {
    const char* d = "0123456789abcdef";
    return {d[b >> 4], d[b & 15]};
  }
  void Need(std::size_t n, const char* what) const {
    if (pos_ + n > size_)
      throw std::runtime_error(std::string("the message ends at byte ") + std::to_string(size_) + " while reading " + what +
                               " at byte " + std::to_string(pos_) + " (truncated, or not this message type)");
  }
  template <class T>
  void Primitive(T& v) {
    constexpr std::size_t n = sizeof(T);
    pos_ += (n - (pos_ - 4) % n) % n;  // alignment, relative to the end of the header
    Need(n, "a field");
    std::uint8_t b[n];
    std::memcpy(b, data_ + pos_, n);
    if (!little_)
      for (std::size_t k = 0; k < n / 2; ++k) std::swap(b[k], b[n - 1 - k]);
    std::memcpy(&v, b, n);
    pos_ += n;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_ = true;
};

class CdrWriter {
 public:
  CdrWriter() : buf_{0, 1, 0, 0} {}  // little endian

  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      Primitive(static_cast<std::uint8_t>(v ? 1 : 0));
    } else if constexpr (std::is_arithmetic_v<T>) {
      Primitive(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      Primitive(static_cast<std::uint32_t>(v.size() + 1));
      buf_.insert(buf_.end(), v.begin(), v.end());
      buf_.push_back(0);
    } else if constexpr (IsStdArray<T>::value) {
      for (const auto& x : v) (*this)(x);
    } else {
      Fields(*this, const_cast<T&>(v));  // Fields() takes the message by reference for both directions
    }
  }

  const std::vector<std::uint8_t>& bytes() const { return buf_; }
  std::vector<std::uint8_t> Take() { return std::move(buf_); }

 private:
  template <class T>
  void Primitive(T v) {
    constexpr std::size_t n = sizeof(T);
    buf_.resize(buf_.size() + (n - (buf_.size() - 4) % n) % n, 0);
    std::uint8_t b[n];
    std::memcpy(b, &v, n);
    buf_.insert(buf_.end(), b, b + n);
  }
  std::vector<std::uint8_t> buf_;
};

/// Decodes a whole message of type T from CDR bytes.
template <class T>
T FromCdr(const std::uint8_t* data, std::size_t size) {
  T msg{};
  CdrReader r(data, size);
  r(msg);
  return msg;
}

template <class T>
std::vector<std::uint8_t> ToCdr(const T& msg) {
  CdrWriter w;
  w(msg);
  return w.Take();
}

}  // namespace kestrel::rosbag2
