// The machinery behind the message tables of messages.h: a message struct lists its fields once,
// in the XML's order, as (name, member) pairs; the wire order (base fields sorted by type size,
// largest first, stable; extensions after, unsorted), the offsets, the lengths and CRC_EXTRA
// are all computed from that list at compile time (MAVLink's serialization rules,
// mavlink-devguide guide/serialization.md). No offset is written by hand anywhere.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace airpilot::mavlink {

static_assert(std::endian::native == std::endian::little,
              "the codec copies fields as they lie in memory: MAVLink is little-endian");

enum class FieldType : uint8_t {
  kUint8,
  kInt8,
  kChar,
  kUint16,
  kInt16,
  kUint32,
  kInt32,
  kFloat,
  kUint64,
  kInt64,
  kDouble,
};

constexpr int SizeOf(FieldType t) {
  switch (t) {
    case FieldType::kUint8:
    case FieldType::kInt8:
    case FieldType::kChar:
      return 1;
    case FieldType::kUint16:
    case FieldType::kInt16:
      return 2;
    case FieldType::kUint32:
    case FieldType::kInt32:
    case FieldType::kFloat:
      return 4;
    case FieldType::kUint64:
    case FieldType::kInt64:
    case FieldType::kDouble:
      return 8;
  }
  return 0;
}

// The XML's type name, as CRC_EXTRA hashes it.
constexpr std::string_view TypeName(FieldType t) {
  switch (t) {
    case FieldType::kUint8:
      return "uint8_t";
    case FieldType::kInt8:
      return "int8_t";
    case FieldType::kChar:
      return "char";
    case FieldType::kUint16:
      return "uint16_t";
    case FieldType::kInt16:
      return "int16_t";
    case FieldType::kUint32:
      return "uint32_t";
    case FieldType::kInt32:
      return "int32_t";
    case FieldType::kFloat:
      return "float";
    case FieldType::kUint64:
      return "uint64_t";
    case FieldType::kInt64:
      return "int64_t";
    case FieldType::kDouble:
      return "double";
  }
  return "";
}

template <class T>
struct ScalarType;
template <>
struct ScalarType<uint8_t> : std::integral_constant<FieldType, FieldType::kUint8> {};
template <>
struct ScalarType<int8_t> : std::integral_constant<FieldType, FieldType::kInt8> {};
template <>
struct ScalarType<char> : std::integral_constant<FieldType, FieldType::kChar> {};
template <>
struct ScalarType<uint16_t> : std::integral_constant<FieldType, FieldType::kUint16> {};
template <>
struct ScalarType<int16_t> : std::integral_constant<FieldType, FieldType::kInt16> {};
template <>
struct ScalarType<uint32_t> : std::integral_constant<FieldType, FieldType::kUint32> {};
template <>
struct ScalarType<int32_t> : std::integral_constant<FieldType, FieldType::kInt32> {};
template <>
struct ScalarType<float> : std::integral_constant<FieldType, FieldType::kFloat> {};
template <>
struct ScalarType<uint64_t> : std::integral_constant<FieldType, FieldType::kUint64> {};
template <>
struct ScalarType<int64_t> : std::integral_constant<FieldType, FieldType::kInt64> {};
template <>
struct ScalarType<double> : std::integral_constant<FieldType, FieldType::kDouble> {};

// A member's wire type: a scalar, or an array (std::array) of scalars.
template <class T>
struct WireType {
  using Element = T;
  static constexpr FieldType kType = ScalarType<T>::value;
  static constexpr int kArrayLength = 0;  // a scalar
};
template <class T, std::size_t N>
struct WireType<std::array<T, N>> {
  using Element = T;
  static constexpr FieldType kType = ScalarType<T>::value;
  static constexpr int kArrayLength = static_cast<int>(N);
  static_assert(N > 0 && N < 256);
};

// One row of a message's table: the XML name, the member, whether it is an extension field.
template <class M, class T>
struct Field {
  std::string_view name;
  T M::*member;
  bool extension;
  using Type = T;
};
template <class M, class T>
constexpr Field<M, T> F(std::string_view name, T M::*member) {
  return {name, member, false};
}
template <class M, class T>
constexpr Field<M, T> Ext(std::string_view name, T M::*member) {
  return {name, member, true};
}

// A field as the codec and the tests see it, whatever its message.
struct FieldInfo {
  std::string_view name;
  FieldType type;
  int array_length;  // 0 for a scalar
  bool extension;
  int offset;  // in the payload
  constexpr int size() const { return SizeOf(type) * (array_length ? array_length : 1); }
};

// The message's fields, in the table's (XML) order, with their wire offsets filled in.
template <class M>
constexpr auto FieldsInXmlOrder() {
  constexpr auto fields = M::Fields();
  constexpr std::size_t n = std::tuple_size_v<decltype(fields)>;
  std::array<FieldInfo, n> out{};
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((out[I] =
          FieldInfo{
              std::get<I>(fields).name,
              WireType<typename std::tuple_element_t<I, decltype(fields)>::Type>::kType,
              WireType<typename std::tuple_element_t<I, decltype(fields)>::Type>::kArrayLength,
              std::get<I>(fields).extension, 0}),
     ...);
  }
  (std::make_index_sequence<n>{});
  // Wire order: base fields by element size, largest first, stable; extensions after, as listed.
  std::array<std::size_t, n> order{};
  std::size_t k = 0;
  for (int size : {8, 4, 2, 1}) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!out[i].extension && SizeOf(out[i].type) == size) order[k++] = i;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (out[i].extension) order[k++] = i;
  }
  int offset = 0;
  for (std::size_t j = 0; j < n; ++j) {
    out[order[j]].offset = offset;
    offset += out[order[j]].size();
  }
  return out;
}

// The same fields in wire order.
template <class M>
constexpr auto FieldsInWireOrder() {
  auto fields = FieldsInXmlOrder<M>();
  for (std::size_t i = 1; i < fields.size(); ++i) {  // insertion sort by offset (constexpr)
    for (std::size_t j = i; j > 0 && fields[j - 1].offset > fields[j].offset; --j) {
      std::swap(fields[j - 1], fields[j]);
    }
  }
  return fields;
}

template <class M>
constexpr int BaseLength() {
  int n = 0;
  for (const FieldInfo& f : FieldsInXmlOrder<M>()) {
    if (!f.extension) n += f.size();
  }
  return n;
}

template <class M>
constexpr int MaxLength() {
  int n = 0;
  for (const FieldInfo& f : FieldsInXmlOrder<M>()) n += f.size();
  return n;
}

// CRC-16/MCRF4XX (X.25): register 0xFFFF, reflected polynomial 0x1021, no final XOR.
constexpr uint16_t CrcAccumulate(uint8_t byte, uint16_t crc) {
  uint8_t t = byte ^ static_cast<uint8_t>(crc & 0xFF);
  t = static_cast<uint8_t>(t ^ (t << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}
constexpr uint16_t CrcAccumulate(std::string_view text, uint16_t crc) {
  for (char c : text) crc = CrcAccumulate(static_cast<uint8_t>(c), crc);
  return crc;
}
constexpr uint16_t kCrcInit = 0xFFFF;

// CRC_EXTRA from a message's name and base fields (serialization.md): "NAME ", then per base
// field in wire order "type " "name " and, for an array, one byte holding its length.
template <class M>
constexpr uint8_t ComputeCrcExtra() {
  uint16_t crc = CrcAccumulate(M::kName, kCrcInit);
  crc = CrcAccumulate(' ', crc);
  for (const FieldInfo& f : FieldsInWireOrder<M>()) {
    if (f.extension) continue;
    crc = CrcAccumulate(TypeName(f.type), crc);
    crc = CrcAccumulate(' ', crc);
    crc = CrcAccumulate(f.name, crc);
    crc = CrcAccumulate(' ', crc);
    if (f.array_length) crc = CrcAccumulate(static_cast<uint8_t>(f.array_length), crc);
  }
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

// Calls fn(name, member reference) for each field of m, in the table's order.
template <class M, class Fn>
constexpr void ForEachField(M& m, Fn&& fn) {
  std::apply([&](const auto&... f) { (fn(f.name, m.*(f.member)), ...); },
             std::remove_const_t<M>::Fields());
}

}  // namespace airpilot::mavlink
