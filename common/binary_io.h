// BinaryWriter / BinaryReader, shared by the checkpoints of agents and envs: scalars, vectors and
// tagged sections <-> a std::ostream /
// std::istream in the host's byte order (checkpoints are for the machine family that wrote
// them). Every read checks that the stream delivered the bytes, so a truncated checkpoint fails
// with a std::runtime_error that names what was being read instead of loading garbage.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <istream>
#include <new>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace airpilot {

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}

  void Bytes(const void* data, size_t n) {
    out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    if (!out_) throw std::runtime_error("checkpoint: writing to the stream failed");
  }
  template <typename T>
  void Scalar(T v) {
    static_assert(std::is_arithmetic_v<T>);
    Bytes(&v, sizeof(T));
  }
  // A four-character tag that opens a section, so that a reader out of step fails at once.
  void Tag(const char (&tag)[5]) { Bytes(tag, 4); }
  template <typename T>
  void Vector(const Eigen::Matrix<T, Eigen::Dynamic, 1>& v) {
    Scalar<int64_t>(v.size());
    if (v.size() > 0) Bytes(v.data(), sizeof(T) * v.size());
  }
  void ByteVector(const std::vector<uint8_t>& v) {
    Scalar<int64_t>(static_cast<int64_t>(v.size()));
    if (!v.empty()) Bytes(v.data(), v.size());
  }
  void DoubleVector(const std::vector<double>& v) {
    Scalar<int64_t>(static_cast<int64_t>(v.size()));
    if (!v.empty()) Bytes(v.data(), sizeof(double) * v.size());
  }
  // A plain value as its bytes, with its size so that a reader built with another layout fails
  // instead of misreading. Eigen's fixed-size types are not "trivially copyable" to the language
  // (they define copy constructors) but are plain arrays; what must never be written this way is
  // anything owning memory (vectors, strings, functions), which a trivial destructor rules out.
  template <typename T>
  void Pod(const T& v) {
    static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>);
    Scalar<int64_t>(static_cast<int64_t>(sizeof(T)));
    PlainBytes(v);
  }
  // A plain value's bytes with its padding zeroed: the padding between and after its members holds
  // whatever the memory held before (or what a copy brought along), so writing it raw would make
  // two equal values give different files. The members' bytes are written as they are, so the
  // layout (and every file written before) is unchanged.
  template <typename T>
  void PlainBytes(const T& v) {
    static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>);
    alignas(T) unsigned char copy[sizeof(T)];
    if constexpr (std::is_trivially_copyable_v<T>) {
      std::memcpy(copy, static_cast<const void*>(&v), sizeof(T));
      __builtin_clear_padding(reinterpret_cast<T*>(copy));
    } else {
      // The compiler clears the padding of trivially copyable types only, and Eigen's fixed sizes
      // have their own copy constructors: copy the value into memory of all zeros and of all
      // ones; the bytes the copy did not write differ between the two and are padding. What the
      // copy carries along is not cleared: padding between scalar members the compiler copies as
      // one block, and inside trivially copyable members. Those bytes come from where the value
      // was built, so equal runs of one build (the same allocations) still write equal bytes,
      // but a value built in other memory may not; writing such types field by field would.
      alignas(T) unsigned char ones[sizeof(T)];
      std::memset(copy, 0x00, sizeof(T));
      std::memset(ones, 0xFF, sizeof(T));
      new (copy) T(v);
      new (ones) T(v);
      for (size_t i = 0; i < sizeof(T); ++i) {
        if (copy[i] != ones[i]) copy[i] = 0;
      }
    }
    Bytes(copy, sizeof(T));
  }

 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::istream& in) : in_(in) {}

  void Bytes(void* data, size_t n, const char* what) {
    in_.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
    if (static_cast<size_t>(in_.gcount()) != n) {
      throw std::runtime_error(std::string("checkpoint truncated or unreadable while reading ") +
                               what);
    }
  }
  template <typename T>
  T Scalar(const char* what) {
    static_assert(std::is_arithmetic_v<T>);
    T v;
    Bytes(&v, sizeof(T), what);
    return v;
  }
  void Tag(const char (&tag)[5]) {
    char got[4];
    Bytes(got, 4, tag);
    if (std::memcmp(got, tag, 4) != 0) {
      // The checksum has passed by now: a wrong section is another kind of checkpoint (another
      // env's, say), not damage.
      throw std::runtime_error(std::string("expected section \"") + tag + "\", found \"" +
                               std::string(got, 4) + "\": a checkpoint of another env or kind");
    }
  }
  // Reads a vector whose length must be `expected` (the architecture fixes every length).
  template <typename T>
  void Vector(Eigen::Matrix<T, Eigen::Dynamic, 1>& v, Eigen::Index expected, const char* what) {
    const int64_t n = Scalar<int64_t>(what);
    if (n != expected) {
      throw std::runtime_error(std::string("checkpoint does not match: ") + what + " has " +
                               std::to_string(n) + " entries, expected " +
                               std::to_string(expected));
    }
    v.resize(n);
    if (n > 0) Bytes(v.data(), sizeof(T) * n, what);
  }
  // A vector of any length up to max_size (a bound that catches a corrupt length).
  void DoubleVector(std::vector<double>& v, size_t max_size, const char* what) {
    const int64_t n = Scalar<int64_t>(what);
    if (n < 0 || n > static_cast<int64_t>(max_size)) {
      throw std::runtime_error(std::string("checkpoint corrupt: ") + what + " has length " +
                               std::to_string(n));
    }
    v.resize(n);
    if (n > 0) Bytes(v.data(), sizeof(double) * n, what);
  }
  template <typename T>
  void Pod(T& v, const char* what) {
    static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>);
    const int64_t n = Scalar<int64_t>(what);
    if (n != static_cast<int64_t>(sizeof(T))) {
      throw std::runtime_error(std::string("checkpoint does not match this build: ") + what +
                               " has " + std::to_string(n) + " bytes, expected " +
                               std::to_string(sizeof(T)));
    }
    Bytes(&v, sizeof(T), what);
  }
  void ByteVector(std::vector<uint8_t>& v, size_t expected, const char* what) {
    const int64_t n = Scalar<int64_t>(what);
    if (n != static_cast<int64_t>(expected)) {
      throw std::runtime_error(std::string("checkpoint does not match: ") + what + " has " +
                               std::to_string(n) + " entries, expected " +
                               std::to_string(expected));
    }
    v.resize(n);
    if (n > 0) Bytes(v.data(), n, what);
  }

 private:
  std::istream& in_;
};

}  // namespace airpilot
