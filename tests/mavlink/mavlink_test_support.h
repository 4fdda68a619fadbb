// Random messages and their fields as text, for the codec's tests and for mavlink_codec_tool,
// which node-mavlink's check drives (tests/mavlink/node/check_codec.js): one piece of code
// writes "name=value" for both. Also what the endpoint's and the SITL vehicle's tests share: a
// ground station's COMMAND_LONG and the packets of a vehicle's frames.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "mavlink/codec.h"
#include "mavlink/parser.h"

namespace airpilot::mavlink::testing {

template <class T>
void RandomScalar(std::mt19937_64& rng, T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    switch (rng() % 4) {
      case 0:
        v = 0;
        break;
      case 1:  // any finite bit pattern
        do {
          using Bits = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;
          Bits bits = static_cast<Bits>(rng());
          std::memcpy(&v, &bits, sizeof(v));
        } while (!std::isfinite(v));
        break;
      default:
        v = static_cast<T>(std::uniform_real_distribution<double>(-1e4, 1e4)(rng));
    }
  } else {
    v = rng() % 4 == 0 ? T{0} : static_cast<T>(rng());
  }
}

template <class T>
void RandomValue(std::mt19937_64& rng, T& v) {
  RandomScalar(rng, v);
}
template <std::size_t N>
void RandomValue(std::mt19937_64& rng, std::array<char, N>& v) {
  v.fill(0);
  const std::size_t n = rng() % (N + 1);  // all N used: no NUL at all
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<char>(32 + rng() % 95);
}
template <class T, std::size_t N>
void RandomValue(std::mt19937_64& rng, std::array<T, N>& v) {
  for (T& e : v) RandomScalar(rng, e);
}

// Every field random; with some chance the whole tail is zero (truncation) or all of it.
template <class M>
M RandomMessage(std::mt19937_64& rng) {
  M m;
  ForEachField(m, [&](std::string_view, auto& v) { RandomValue(rng, v); });
  if (rng() % 8 == 0) {
    ForEachField(m, [&](std::string_view, auto& v) { std::memset(&v, 0, sizeof(v)); });
  }
  return m;
}

template <class T>
std::string ScalarText(T v) {
  char buf[64];
  if constexpr (std::is_same_v<T, float>) {
    std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  } else if constexpr (std::is_same_v<T, double>) {
    std::snprintf(buf, sizeof(buf), "%.17g", v);
  } else if constexpr (std::is_signed_v<T>) {
    std::snprintf(buf, sizeof(buf), "%lld", static_cast<long long>(v));
  } else {
    std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(v));
  }
  return buf;
}
template <class T>
std::string ValueText(const T& v) {
  return ScalarText(v);
}
// Text fields: the bytes up to the first NUL, in hex (node-mavlink reads them so).
template <std::size_t N>
std::string ValueText(const std::array<char, N>& v) {
  std::string out;
  char buf[3];
  for (char c : v) {
    if (c == 0) break;
    std::snprintf(buf, sizeof(buf), "%02x", static_cast<unsigned char>(c));
    out += buf;
  }
  return out;
}
template <class T, std::size_t N>
std::string ValueText(const std::array<T, N>& v) {
  std::string out;
  for (const T& e : v) {
    if (!out.empty()) out += ',';
    out += ScalarText(e);
  }
  return out;
}

// "NAME field=value field=value ..." in the table's order.
template <class M>
std::string MessageText(const M& m) {
  std::string out(M::kName);
  ForEachField(m, [&](std::string_view name, const auto& v) {
    out += " ";
    out += name;
    out += '=';
    out += ValueText(v);
  });
  return out;
}

inline std::string Hex(std::span<const uint8_t> bytes) {
  std::string out;
  char buf[3];
  for (uint8_t b : bytes) {
    std::snprintf(buf, sizeof(buf), "%02x", b);
    out += buf;
  }
  return out;
}

inline std::vector<uint8_t> Unhex(const std::string& hex) {
  std::vector<uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// A ground station's COMMAND_LONG to component 1 of `target_system`, with its first parameters.
inline CommandLong CommandTo(uint16_t command, float p1 = 0, float p2 = 0, float p3 = 0,
                             uint8_t target_system = 1) {
  CommandLong c;
  c.target_system = target_system;
  c.target_component = 1;
  c.command = command;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  return c;
}

// The packets of `frames` as one receiver parses them; its counts into `stats` when given.
inline std::vector<Packet> ParsePackets(const std::vector<Frame>& frames,
                                        ParserStats* stats = nullptr) {
  Parser parser;
  std::vector<Packet> out;
  for (const Frame& f : frames) {
    parser.Push(f.span());
    Packet p;
    while (parser.Next(&p)) out.push_back(p);
  }
  if (stats != nullptr) *stats = parser.stats();
  return out;
}

}  // namespace airpilot::mavlink::testing
