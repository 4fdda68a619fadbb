// The RAII HDF5 layer against the real library: what is written reads back, and every failure
// names the file and the object.
#include "experiments/hdf5/h5.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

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
    f.Close();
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
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos);
  }
  std::ofstream(Path("junk.h5")) << "not an HDF5 file";
  EXPECT_FALSE(IsReadableHdf5(Path("junk.h5")));
  EXPECT_THROW(File::OpenReadOnly(Path("junk.h5")), std::runtime_error);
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
  EXPECT_THROW(root.WriteDoubles("bad", {1, 2, 3}, {2}), std::invalid_argument);
  EXPECT_THROW(root.CreateGroup("name/with/missing/parents"), std::runtime_error);
}

TEST_F(H5Test, AFileCutShortIsNotReadable) {
  {
    File f = File::Create(Path("d.h5"));
    Group root = f.root();
    root.WriteDoubles("v", std::vector<double>(100000, 1.0), {100000});
  }
  const auto size = fs::file_size(Path("d.h5"));
  fs::resize_file(Path("d.h5"), size / 2);
  EXPECT_FALSE(IsReadableHdf5(Path("d.h5")));
}

}  // namespace
}  // namespace airpilot::h5
