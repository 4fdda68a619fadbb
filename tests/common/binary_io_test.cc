// BinaryWriter::Field and Pod: a value's padding never reaches the stream, so two equal values
// give equal bytes whatever the memory they live in held before; Pod takes padding-free integer
// data only, and a field list of another build is refused by its byte count.
#include "common/binary_io.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstring>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

namespace airpilot {
namespace {

// With padding after `flag` and `valid`, Eigen members, a quaternion and arrays.
struct Padded {
  bool flag = false;
  double value = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool valid = false;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  std::array<bool, 3> saturated = {false, false, false};
  int count = 0;
  uint64_t words[2] = {0, 0};

  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.flag, s.value, s.position, s.valid, s.attitude, s.saturated, s.count, s.words);
  }
};
// The bytes of the members, as Field writes them (bools as one byte each).
constexpr size_t kPaddedValueBytes = 1 + 8 + 24 + 1 + 32 + 3 + 4 + 16;
static_assert(sizeof(Padded) > kPaddedValueBytes, "the test needs padding");

// Pod refuses what has padding or floating point, and takes padding-free integer data.
struct IntsWithPadding {
  uint8_t a;
  uint32_t b;
};
struct Ints {
  uint32_t a, b;
};
static_assert(!std::has_unique_object_representations_v<IntsWithPadding>);
static_assert(!std::has_unique_object_representations_v<Padded>);
static_assert(std::has_unique_object_representations_v<Ints>);

void Set(Padded& p) {
  p.flag = true;
  p.value = 2.5;
  p.position = Eigen::Vector3d(1.0, -2.0, 3.0);
  p.valid = true;
  p.attitude = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  p.saturated = {true, false, true};
  p.count = 7;
  p.words[0] = 11;
  p.words[1] = 1ull << 40;
}

// Builds a Padded in memory filled with `fill`, sets its members, writes it with Field.
std::string WrittenFrom(unsigned char fill) {
  alignas(Padded) unsigned char memory[sizeof(Padded)];
  std::memset(memory, fill, sizeof(Padded));
  Padded* v = new (memory) Padded;  // the padding keeps the fill
  Set(*v);
  std::ostringstream out;
  BinaryWriter(out).Field(*v);
  v->~Padded();
  return out.str();
}

TEST(BinaryIoTest, EqualValuesInDirtyMemoryWriteEqualBytesWithoutPadding) {
  const std::string a = WrittenFrom(0xAB);
  EXPECT_EQ(a, WrittenFrom(0xCD));
  EXPECT_EQ(a, WrittenFrom(0x00));
  // The members' bytes and the byte count after them, no padding.
  ASSERT_EQ(a.size(), kPaddedValueBytes + sizeof(int64_t));
  int64_t count = 0;
  std::memcpy(&count, a.data() + kPaddedValueBytes, sizeof(count));
  EXPECT_EQ(count, static_cast<int64_t>(kPaddedValueBytes));

  Padded back;
  std::istringstream in(a);
  BinaryReader(in).Field(back, "padded");
  Padded want;
  Set(want);
  EXPECT_EQ(back.flag, want.flag);
  EXPECT_EQ(back.value, want.value);
  EXPECT_EQ(back.position, want.position);
  EXPECT_EQ(back.valid, want.valid);
  EXPECT_EQ(back.attitude.coeffs(), want.attitude.coeffs());
  EXPECT_EQ(back.saturated, want.saturated);
  EXPECT_EQ(back.count, want.count);
  EXPECT_EQ(back.words[0], want.words[0]);
  EXPECT_EQ(back.words[1], want.words[1]);
}

// A build whose field list is shorter reads fewer bytes than were written: refused, not misread.
struct Shorter {
  bool flag = false;
  double value = 0.0;
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.flag, s.value);
  }
};

TEST(BinaryIoTest, AFieldListOfAnotherBuildIsRefused) {
  std::istringstream in(WrittenFrom(0x00));
  Shorter back;
  try {
    BinaryReader(in).Field(back, "the state");
    FAIL() << "read a longer field list without noticing";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not match this build: the state"), std::string::npos)
        << e.what();
  }
}

TEST(BinaryIoTest, PodWritesPaddingFreeIntegersWithTheirSize) {
  std::ostringstream out;
  BinaryWriter(out).Pod(Ints{3, 4});
  ASSERT_EQ(out.str().size(), sizeof(int64_t) + sizeof(Ints));
  Ints back{0, 0};
  std::istringstream in(out.str());
  BinaryReader(in).Pod(back, "ints");
  EXPECT_EQ(back.a, 3u);
  EXPECT_EQ(back.b, 4u);
}

}  // namespace
}  // namespace airpilot
