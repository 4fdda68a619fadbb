// The RAII HDF5 layer against the real library: what is written reads back, and every failure
// names the file and the object.
#include "experiments/hdf5/h5.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/errors.h"
#include "experiments/hdf5/h5_seal.h"
#include "experiments/hdf5/h5_tree.h"
#include "tests/support/temp_dir.h"

namespace airpilot::h5 {
namespace {

namespace fs = std::filesystem;

class H5Test : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  airpilot::testing::TempDir temp_{"h5_test"};
  const fs::path& dir_ = temp_.path();
};

TEST_F(H5Test, DatasetsAndAttributesRoundTrip) {
  {
    File f = File::Create(Path("a.h5"));
    Group root = f.root();
    Group g = root.CreateGroup("runs");
    Group r = g.CreateGroup("r1");
    r.SetAttribute("status", "complete");
    r.SetAttribute("wall_s", 1.25);
    r.SetAttribute("seed", int64_t{7});
    r.WriteDoubles("position", {1, 2, 3, 4, 5, 6}, {2, 3}, "m", "ENU");
    r.WriteInts("steps", {10, -20}, {2});
    r.WriteDoubles("empty", {}, {0, 3}, "m/s");
    r.WriteDoubles("special", {std::numeric_limits<double>::infinity(), NAN}, {2});
    r.WriteString("config_toml", "[run]\nseed = 7\n");
    f.Commit();
  }
  File f = File::OpenReadOnly(Path("a.h5"));
  const Group r = f.root().OpenGroup("runs").OpenGroup("r1");
  EXPECT_EQ(r.path(), "/runs/r1");
  EXPECT_EQ(r.StringAttribute("status"), "complete");
  EXPECT_EQ(r.DoubleAttribute("wall_s"), 1.25);
  EXPECT_EQ(r.IntAttribute("seed"), 7);
  EXPECT_EQ(r.AttributeNames(), (std::vector<std::string>{"seed", "status", "wall_s"}));
  const Array<double> p = r.ReadDoubles("position");
  EXPECT_EQ(p.shape, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(p.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r.DatasetStringAttribute("position", "units"), "m");
  EXPECT_EQ(r.DatasetStringAttribute("position", "doc"), "ENU");
  EXPECT_EQ(r.DatasetStringAttribute("steps", "units"), "1");  // dimensionless, still labelled
  EXPECT_EQ(r.ReadInts("steps").values, (std::vector<int64_t>{10, -20}));
  const Array<double> e = r.ReadDoubles("empty");
  EXPECT_EQ(e.shape, (std::vector<hsize_t>{0, 3}));
  EXPECT_TRUE(e.values.empty());
  const Array<double> s = r.ReadDoubles("special");
  EXPECT_TRUE(std::isinf(s.values[0]));
  EXPECT_TRUE(std::isnan(s.values[1]));
  EXPECT_EQ(r.ReadString("config_toml"), "[run]\nseed = 7\n");
  EXPECT_EQ(r.Children(),
            (std::vector<std::string>{"config_toml", "empty", "position", "special", "steps"}));
  EXPECT_FALSE(r.IsGroup("position"));
}

TEST_F(H5Test, AttributesAreReplacedAndGroupsRemovedAndCopied) {
  File f = File::Create(Path("b.h5"));
  Group root = f.root();
  root.SetAttribute("x", "one");
  root.SetAttribute("x", "two");
  EXPECT_EQ(root.StringAttribute("x"), "two");
  Group a = root.CreateGroup("a");
  a.WriteDoubles("v", {1.5}, {1});
  Group b = root.CreateGroup("b");
  b.CopyFrom(root, "a", "copy");
  EXPECT_EQ(b.OpenGroup("copy").ReadDoubles("v").values, std::vector<double>{1.5});
  root.Remove("a");
  EXPECT_FALSE(root.Has("a"));
  EXPECT_TRUE(root.Has("b"));
}

TEST_F(H5Test, FailuresNameTheFileAndObject) {
  try {
    File::OpenReadOnly(Path("missing.h5"));
    FAIL();
  } catch (const airpilot::BadInputError& e) {  // bad input: exit 2
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos);
  }
  std::ofstream(Path("junk.h5")) << "not an HDF5 file";
  EXPECT_FALSE(IsReadableHdf5(Path("junk.h5")));
  EXPECT_THROW(File::OpenReadOnly(Path("junk.h5")), CorruptFileError);
  File f = File::Create(Path("c.h5"));
  Group root = f.root();
  root.SetAttribute("name", "text");
  try {
    root.ReadDoubles("nothing");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c.h5:/nothing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(root.IntAttribute("name"), std::runtime_error);  // a string, not an integer
  EXPECT_THROW(root.OpenGroup("none"), std::runtime_error);
  EXPECT_THROW(root.WriteDoubles("bad", {1, 2, 3}, {2}), std::logic_error);
  EXPECT_THROW(root.CreateGroup("name/with/missing/parents"), std::runtime_error);
}

TEST_F(H5Test, AFileCutShortIsNotReadable) {
  {
    File f = File::Create(Path("d.h5"));
    Group root = f.root();
    root.WriteDoubles("v", std::vector<double>(100000, 1.0), {100000});
    f.Commit();
  }
  const auto size = fs::file_size(Path("d.h5"));
  fs::resize_file(Path("d.h5"), size / 2);
  EXPECT_FALSE(IsReadableHdf5(Path("d.h5")));
}

// What cannot be an HDF5 file at all (nothing there, a folder, a device, an empty or a text file)
// is bad input, airpilot::BadInputError (exit 2), named for what it is.
TEST_F(H5Test, WhatIsNoHdf5FileAtAllIsRefusedNamingWhatItIs) {
  const auto message = [](const std::string& path) {
    try {
      File::OpenReadOnly(path);
    } catch (const airpilot::BadInputError& e) {
      return std::string(e.what());
    }
    return std::string("opened or failed otherwise");
  };
  std::ofstream(Path("empty.h5")).close();
  std::ofstream(Path("text.h5")) << "not hdf5\n";
  EXPECT_EQ(message(Path("none.h5")), Path("none.h5") + ": no such file");
  EXPECT_EQ(message(dir_.string()),
            dir_.string() + " is not a regular file (a folder or a device), not an HDF5 file");
  EXPECT_EQ(message("/dev/null"),
            "/dev/null is not a regular file (a folder or a device), not an HDF5 file");
  EXPECT_EQ(message(Path("empty.h5")), Path("empty.h5") + " is empty (0 bytes), not an HDF5 file");
  EXPECT_NE(message(Path("text.h5")).find(Path("text.h5") + " is not an HDF5 file"),
            std::string::npos)
      << message(Path("text.h5"));
  EXPECT_THROW(File::OpenForUpdate(Path("empty.h5")), airpilot::BadInputError);
}

// A file of one large dataset, committed; returns the offset of a byte inside its data.
size_t WriteBigFile(const std::string& path) {
  File f = File::Create(path);
  Group root = f.root();
  Group runs = root.CreateGroup("runs");
  std::vector<double> v(200000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.001 * i) * 1e3;  // poorly compressible
  runs.CreateGroup("r1").WriteDoubles("v", v, {v.size()}, "m");
  f.Commit();
  return fs::file_size(path) / 2;  // the chunks fill most of the file
}

void FlipByte(const std::string& path, size_t offset) {
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(offset);
  const char c = static_cast<char>(io.get());
  io.seekp(offset);
  io.put(static_cast<char>(c ^ 0x5a));
}

TEST_F(H5Test, NothingReachesTheDiskBeforeCommitAndACommitIsSealed) {
  {
    File f = File::Create(Path("never.h5"));
    f.root().SetAttribute("x", "y");
  }  // destroyed without Commit: discarded
  EXPECT_FALSE(fs::exists(Path("never.h5")));
  WriteBigFile(Path("big.h5"));
  // Over the commit's 1 MiB read-back buffer, of data that does not repeat: a read-back that
  // compared a buffer with the wrong offset of the bytes written would refuse the commit.
  EXPECT_GT(fs::file_size(Path("big.h5")), uintmax_t{1} << 20);
  EXPECT_EQ(CheckSeal(Path("big.h5")), SealState::kMatches);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  File f = File::OpenReadOnly(Path("big.h5"));
  EXPECT_EQ(f.root().OpenGroup("runs").OpenGroup("r1").ReadDoubles("v").values.size(), 200000u);
  EXPECT_NO_THROW(VerifyTree(f.root()));
}

TEST_F(H5Test, AnUpdateChangesTheFileOnlyWhenCommittedAndReseals) {
  WriteBigFile(Path("u.h5"));
  {
    File f = File::OpenForUpdate(Path("u.h5"));
    f.root().SetAttribute("note", "uncommitted");
  }
  EXPECT_FALSE(File::OpenReadOnly(Path("u.h5")).root().HasAttribute("note"));
  {
    File f = File::OpenForUpdate(Path("u.h5"));
    f.root().SetAttribute("note", "kept");
    f.Commit();
  }
  EXPECT_EQ(CheckSeal(Path("u.h5")), SealState::kMatches);
  EXPECT_EQ(File::OpenReadOnly(Path("u.h5")).root().StringAttribute("note"), "kept");
}

TEST_F(H5Test, ADamagedSealedFileIsRefusedNamingTheDamagedDataset) {
  const size_t inside = WriteBigFile(Path("bad.h5"));
  FlipByte(Path("bad.h5"), inside);
  EXPECT_EQ(CheckSeal(Path("bad.h5")), SealState::kBroken);
  EXPECT_FALSE(IsReadableHdf5(Path("bad.h5")));
  try {
    File::OpenReadOnly(Path("bad.h5"));
    FAIL();
  } catch (const CorruptFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/runs/r1/v"), std::string::npos) << e.what();
  }
}

TEST_F(H5Test, FletcherChecksumsCatchADamagedChunkInAnUnsealedFile) {
  const size_t inside = WriteBigFile(Path("old.h5"));
  fs::resize_file(Path("old.h5"), fs::file_size(Path("old.h5")) - 32);  // as written before seals
  EXPECT_EQ(CheckSeal(Path("old.h5")), SealState::kNone);
  EXPECT_TRUE(IsReadableHdf5(Path("old.h5")));
  FlipByte(Path("old.h5"), inside);
  File f = File::OpenReadOnly(Path("old.h5"));  // no seal to check: the data's own checksums
  const Group r = f.root().OpenGroup("runs").OpenGroup("r1");
  EXPECT_THROW(r.ReadDoubles("v"), CorruptFileError);
  try {
    VerifyTree(f.root());
    FAIL();
  } catch (const CorruptFileError& e) {
    EXPECT_NE(std::string(e.what()).find("old.h5:/runs/r1/v"), std::string::npos) << e.what();
  }
}

// Two copies of a run: the same data but for the skipped attribute, then one difference at a time,
// each named by its path below the first group (merge refuses a run whose copies differ, naming
// the place).
TEST_F(H5Test, FirstDifferenceNamesWhereTwoTreesDiffer) {
  File f = File::Create(Path("d.h5"));
  Group root = f.root();
  auto make = [&root](const std::string& name, double wall_s) {
    Group g = root.CreateGroup(name);
    g.SetAttribute("wall_s", wall_s);
    g.SetAttribute("status", "complete");
    g.SetAttribute("seed", int64_t{3});
    g.WriteString("config_toml", "[run]\nseed = 3\n");
    Group e = g.CreateGroup("evaluation");
    e.WriteDoubles("returns", {1.5, NAN, -2.0}, {3}, "1", "returns");
    e.WriteInts("steps", {4, 5}, {2});
    return g;
  };
  Group a = make("a", 1.0);
  Group b = make("b", 2.0);
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "");  // NaN equals NaN: same bytes
  EXPECT_EQ(FirstDifference(a, b), "/a@wall_s");
  b.SetAttribute("seed", int64_t{4});
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a@seed");
  b.SetAttribute("seed", int64_t{3});
  b.SetAttribute("status", "complete ");
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a@status");
  b.SetAttribute("status", "complete");
  b.SetAttribute("extra", "x");
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a@extra (in one only)");
  root.Remove("b");
  b = make("b", 2.0);
  Group e = b.OpenGroup("evaluation");
  e.Remove("returns");
  e.WriteDoubles("returns", {1.5, NAN, std::nextafter(-2.0, 0.0)}, {3}, "1", "returns");
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/evaluation/returns");
  e.Remove("returns");
  e.WriteDoubles("returns", {1.5, NAN, -2.0}, {1, 3}, "1", "returns");  // another shape
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/evaluation/returns");
  e.Remove("returns");
  e.WriteDoubles("returns", {1.5, NAN, -2.0}, {3}, "m", "returns");  // another unit
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/evaluation/returns@units");
  e.Remove("returns");
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/evaluation/returns (in one only)");
  root.Remove("b");
  b = make("b", 2.0);
  b.Remove("config_toml");
  b.WriteString("config_toml", "[run]\nseed = 4\n");
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/config_toml");
  root.Remove("b");
  b = make("b", 2.0);
  b.OpenGroup("evaluation").SetAttribute("wall_s", 9.0);  // skipped on the run's group only
  EXPECT_EQ(FirstDifference(a, b, {"wall_s"}), "/a/evaluation@wall_s (in one only)");
}

}  // namespace
}  // namespace airpilot::h5
