// TableWriter: Finish() writes the column list and reports its failure as an exception; the
// destructor writes nothing (an HDF5 error there could only end in std::terminate).
#include "experiments/results/table_writer.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

TEST(TableWriterTest, FinishListsTheColumnsAndTheDestructorWritesNothing) {
  h5::File file = h5::File::Create((testing::TestTempFolder() / "t.h5").string());
  h5::Group root = file.root();
  {
    TableWriter t(root, "finished", 2, "a finished table");
    t.Column("a", {1.0, 2.0}, "m", "first");
    t.Column("b", {3.0, 4.0}, "s", "second");
    t.Finish();
    EXPECT_THROW(t.Column("c", {5.0, 6.0}, "", ""), std::logic_error);
  }
  {
    TableWriter t(root, "unfinished", 1, "");
    t.Column("a", {1.0}, "", "");
  }  // destroyed without Finish(), as by an exception on the way
  EXPECT_EQ(root.OpenGroup("finished").StringAttribute("columns"), "a,b");
  EXPECT_FALSE(root.OpenGroup("unfinished").HasAttribute("columns"));
  EXPECT_EQ(root.OpenGroup("unfinished").IntAttribute("rows"), 1);
}

TEST(TableWriterTest, AFailedFinishingWriteThrowsFromFinish) {
  h5::File file = h5::File::Create((testing::TestTempFolder() / "t.h5").string());
  h5::Group root = file.root();
  TableWriter t(root, "table", 1, "");
  t.Column("a", {1.0}, "", "");
  // The table's group closed behind the writer's back (a second owner of its id, dropped):
  // its last write fails.
  { h5::Handle second_owner(t.group().id()); }
  EXPECT_THROW(t.Finish(), std::runtime_error);
}  // and its destruction afterwards releases quietly

}  // namespace
}  // namespace airpilot
