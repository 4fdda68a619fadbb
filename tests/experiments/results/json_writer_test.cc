// JsonWriter: what the --json outputs rely on beyond nlohmann-json itself: keys in the order
// written, nesting, and null for non-finite numbers.
#include "experiments/results/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace airpilot {
namespace {

TEST(JsonWriterTest, KeepsOrderAndNesting) {
  JsonWriter j;
  j.BeginObject()
      .Value("b", 1)
      .Value("a", 2L)
      .Value("ok", true)
      .Value("name", std::string("x\"y\n"))
      .BeginArray("v")
      .Value(nullptr, 0.5)
      .BeginObject()
      .Value("k", "s")
      .EndObject()
      .EndArray()
      .EndObject();
  EXPECT_EQ(j.str(), R"({"b":1,"a":2,"ok":true,"name":"x\"y\n","v":[0.5,{"k":"s"}]})");
}

TEST(JsonWriterTest, WholeNumbersPrintAsIntegers) {
  JsonWriter j;
  j.BeginArray().Value(nullptr, 3.0).Value(nullptr, -2.0).Value(nullptr, 1e300).EndArray();
  EXPECT_EQ(j.str(), "[3,-2,1e+300]");
}

TEST(JsonWriterTest, NonFiniteNumbersBecomeNull) {
  JsonWriter j;
  j.BeginObject()
      .Value("inf", std::numeric_limits<double>::infinity())
      .Value("nan", std::nan(""))
      .Value("neg", -std::numeric_limits<double>::infinity())
      .Vector3("p", std::vector<double>{1.0, NAN, 2.25})
      .EndObject();
  EXPECT_EQ(j.str(), R"({"inf":null,"nan":null,"neg":null,"p":[1,null,2.25]})");
}

}  // namespace
}  // namespace airpilot
