// BinaryWriter::Pod and PlainBytes: a value's padding never reaches the stream, so two equal
// values give equal bytes whatever the memory they live in held before.
#include "common/binary_io.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstring>
#include <new>
#include <sstream>
#include <string>

namespace airpilot {
namespace {

// Trivially copyable, with 7 bytes of padding after `flag` and 4 after `count`.
struct Padded {
  bool flag;
  double value;
  int count;
};
static_assert(sizeof(Padded) == 24);

// Not trivially copyable (Eigen's copy constructor), with padding after `valid`.
struct PaddedEigen {
  Eigen::Vector3d position;
  bool valid;
  double time;
};

// Builds T in memory filled with `fill`, sets its members through `set`, writes it with Pod.
template <typename T, typename Set>
std::string WrittenFrom(unsigned char fill, Set set) {
  alignas(T) unsigned char memory[sizeof(T)];
  std::memset(memory, fill, sizeof(T));
  T* v = new (memory) T;  // default-initialised: the padding keeps the fill
  set(*v);
  std::ostringstream out;
  BinaryWriter(out).Pod(*v);
  return out.str();
}

TEST(BinaryIoTest, EqualPlainValuesInDirtyMemoryWriteEqualBytes) {
  const auto set = [](Padded& p) {
    p.flag = true;
    p.value = 2.5;
    p.count = 7;
  };
  const std::string a = WrittenFrom<Padded>(0xAB, set);
  const std::string b = WrittenFrom<Padded>(0xCD, set);
  EXPECT_EQ(a, b);
  // The padding is written as zeros, the members as they are (the layout is unchanged).
  ASSERT_EQ(a.size(), sizeof(int64_t) + sizeof(Padded));
  const std::string body = a.substr(sizeof(int64_t));
  EXPECT_EQ(body.substr(1, 7), std::string(7, '\0'));
  EXPECT_EQ(body.substr(20, 4), std::string(4, '\0'));
  Padded back;
  std::istringstream in(a);
  BinaryReader(in).Pod(back, "padded");
  EXPECT_TRUE(back.flag);
  EXPECT_EQ(back.value, 2.5);
  EXPECT_EQ(back.count, 7);
}

TEST(BinaryIoTest, EqualEigenValuesInDirtyMemoryWriteEqualBytes) {
  const auto set = [](PaddedEigen& p) {
    p.position = Eigen::Vector3d(1.0, -2.0, 3.0);
    p.valid = true;
    p.time = 0.125;
  };
  const std::string a = WrittenFrom<PaddedEigen>(0xAB, set);
  EXPECT_EQ(a, WrittenFrom<PaddedEigen>(0x5C, set));
  PaddedEigen back;
  std::istringstream in(a);
  BinaryReader(in).Pod(back, "padded");
  EXPECT_EQ(back.position, Eigen::Vector3d(1.0, -2.0, 3.0));
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.time, 0.125);
}

}  // namespace
}  // namespace airpilot
