// BinaryWriter / BinaryReader, shared by the checkpoints of agents and envs: scalars, vectors,
// tagged sections and structs member by member (their field lists) <-> a std::ostream /
// std::istream in the host's byte order (checkpoints are for the machine family that wrote
// them). No padding byte is ever written, so equal states give equal files. Every read checks that
// the stream delivered the bytes, so a truncated checkpoint fails with a std::runtime_error that
// names what was being read instead of loading garbage.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace airpilot {

// What Field dispatches on.
namespace binary_io {

template <typename T>
struct IsStdArray : std::false_type {};
template <typename T, size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
template <typename T>
struct IsQuaternion : std::false_type {};
template <typename S, int O>
struct IsQuaternion<Eigen::Quaternion<S, O>> : std::true_type {};
template <typename T>
concept FixedEigenMatrix =
    std::is_base_of_v<Eigen::PlainObjectBase<T>, T> && T::SizeAtCompileTime != Eigen::Dynamic;
// A visitor that takes any members, to detect a field list.
struct AnyMembers {
  template <typename... M>
  void operator()(M&...) const {}
};
template <typename T>
concept HasFieldList = requires(T& v) {
  T::Fields(v, AnyMembers{});
};

}  // namespace binary_io

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}

  void Bytes(const void* data, size_t n) {
    out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    if (!out_) throw std::runtime_error("checkpoint: writing to the stream failed");
    written_ += static_cast<int64_t>(n);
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
  // A value whose every byte is a value byte (integers, and arrays or padding-free structs of
  // them: std::has_unique_object_representations), as its bytes with its size so that a reader
  // built with another layout fails. Anything with padding, floating point or Eigen members goes
  // through Field, member by member, so that no padding byte ever reaches a file.
  template <typename T>
  void Pod(const T& v) {
    static_assert(std::has_unique_object_representations_v<T> && !std::is_pointer_v<T>,
                  "Pod writes padding-free integer data only: write this type with Field");
    Scalar<int64_t>(static_cast<int64_t>(sizeof(T)));
    Bytes(&v, sizeof(T));
  }
  // One value, member by member, so that no padding is written: arithmetic values (bool as one
  // byte), enums, fixed-size Eigen matrices and quaternions (their coefficients), C and std
  // arrays of these, types with a field list (a static `Fields(self, visit)` that calls
  // visit(member, ...) on every member, in the struct itself, one place per struct) and types
  // with their own Write(BinaryWriter&). A field-list type is followed by the byte count of its
  // members, which BinaryReader::Field checks, so that a reader built with another field list
  // fails instead of misreading.
  template <typename T>
  void Field(const T& v) {
    if constexpr (binary_io::HasFieldList<T>) {
      const int64_t start = written_;
      FieldBody(v);
      Scalar<int64_t>(written_ - start);
    } else {
      FieldBody(v);
    }
  }

 private:
  template <typename T>
  void FieldBody(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      Scalar<uint8_t>(v ? 1 : 0);
    } else if constexpr (std::is_arithmetic_v<T>) {
      Scalar(v);
    } else if constexpr (std::is_enum_v<T>) {
      Scalar(static_cast<std::underlying_type_t<T>>(v));
    } else if constexpr (std::is_array_v<T> || binary_io::IsStdArray<T>::value) {
      for (const auto& e : v) FieldBody(e);
    } else if constexpr (binary_io::FixedEigenMatrix<T>) {
      for (Eigen::Index i = 0; i < v.size(); ++i) FieldBody(v.coeff(i));
    } else if constexpr (binary_io::IsQuaternion<T>::value) {
      FieldBody(v.coeffs());
    } else if constexpr (binary_io::HasFieldList<T>) {
      T::Fields(v, [this](const auto&... member) { (FieldBody(member), ...); });
    } else if constexpr (requires { v.Write(*this); }) {
      v.Write(*this);
    } else {
      static_assert(sizeof(T) == 0, "Field: give this type a Fields list or Write / Read");
    }
  }

  std::ostream& out_;
  int64_t written_ = 0;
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
    read_ += static_cast<int64_t>(n);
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
    static_assert(std::has_unique_object_representations_v<T> && !std::is_pointer_v<T>,
                  "Pod reads padding-free integer data only: read this type with Field");
    const int64_t n = Scalar<int64_t>(what);
    if (n != static_cast<int64_t>(sizeof(T))) {
      throw std::runtime_error(std::string("checkpoint does not match this build: ") + what +
                               " has " + std::to_string(n) + " bytes, expected " +
                               std::to_string(sizeof(T)));
    }
    Bytes(&v, sizeof(T), what);
  }
  // The value BinaryWriter::Field wrote; a field-list type whose byte count differs from what
  // this build's list read was written by another build and is refused.
  template <typename T>
  void Field(T& v, const char* what) {
    if constexpr (binary_io::HasFieldList<T>) {
      const int64_t start = read_;
      FieldBody(v, what);
      const int64_t got = read_ - start;
      const int64_t n = Scalar<int64_t>(what);
      if (n != got) {
        throw std::runtime_error(std::string("checkpoint does not match this build: ") + what +
                                 " has " + std::to_string(n) + " bytes, this build reads " +
                                 std::to_string(got));
      }
    } else {
      FieldBody(v, what);
    }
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
  template <typename T>
  void FieldBody(T& v, const char* what) {
    if constexpr (std::is_same_v<T, bool>) {
      v = Scalar<uint8_t>(what) != 0;
    } else if constexpr (std::is_arithmetic_v<T>) {
      v = Scalar<T>(what);
    } else if constexpr (std::is_enum_v<T>) {
      v = static_cast<T>(Scalar<std::underlying_type_t<T>>(what));
    } else if constexpr (std::is_array_v<T> || binary_io::IsStdArray<T>::value) {
      for (auto& e : v) FieldBody(e, what);
    } else if constexpr (binary_io::FixedEigenMatrix<T>) {
      for (Eigen::Index i = 0; i < v.size(); ++i) FieldBody(v.coeffRef(i), what);
    } else if constexpr (binary_io::IsQuaternion<T>::value) {
      FieldBody(v.coeffs(), what);
    } else if constexpr (binary_io::HasFieldList<T>) {
      T::Fields(v, [this, what](auto&... member) { (FieldBody(member, what), ...); });
    } else if constexpr (requires { v.Read(*this); }) {
      v.Read(*this);
    } else {
      static_assert(sizeof(T) == 0, "Field: give this type a Fields list or Write / Read");
    }
  }

  std::istream& in_;
  int64_t read_ = 0;
};

}  // namespace airpilot
