// The controller table: every name is a valid run.controller and flies an action mode the task
// accepts, so that a sweep over run.controller never builds an env it cannot step.
#include "experiments/config/controllers.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "common/errors.h"
#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

TEST(ControllersTest, EveryControllerLoadsWithItsActionMode) {
  for (const ControllerInfo& c : Controllers()) {
    const RunConfig config =
        LoadRunConfig("", {"run.controller=" + c.name, "task.action_mode=" + c.action_mode});
    EXPECT_EQ(config.run.controller, c.name);
    EXPECT_EQ(config.env.task.action_mode, c.action_mode);
  }
}

TEST(ControllersTest, UnknownNamesAreRefusedWithTheKnownOnes) {
  EXPECT_THROW(LoadRunConfig("", {"run.controller=nobody"}), config::ConfigError);
  try {
    FindController("nobody");
    ADD_FAILURE() << "no exception";
  } catch (const airpilot::BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("px4-default"), std::string::npos);
  }
  EXPECT_EQ(JoinNames(ControllerNames(true)), "airpilot, steady-state and pure-drl");
  EXPECT_EQ(JoinNames({"a"}, " or "), "a");
}

}  // namespace
}  // namespace airpilot
