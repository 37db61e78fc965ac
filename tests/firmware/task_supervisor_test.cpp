// Task check-in: a task that stops checking in stops the watchdog kick within its allowance,
// and one that comes back alive lets it go out again.
#include <gtest/gtest.h>

#include <cstdint>

#include "dct/tcu/task_supervisor.hpp"

namespace dct::tcu {
namespace {

// One 1 ms run: the clutch task checks in every run, the strategy task when `strategy` is set.
bool RunOnce(TaskSupervisor& s, bool clutch, bool strategy) {
  s.BeginRun();
  if (clutch) s.CheckIn(SupervisedTask::kClutch);
  if (strategy) s.CheckIn(SupervisedTask::kStrategy);
  return s.AllAlive();
}

TEST(TaskSupervisor, BothTasksOnTheirCadenceAreAlive) {
  TaskSupervisor s{{1, 10}};
  for (int run = 0; run < 1000; ++run) {
    ASSERT_TRUE(RunOnce(s, true, run % 10 == 0)) << "run " << run;
  }
}

TEST(TaskSupervisor, AClutchTaskThatMissesOneRunStopsTheKick) {
  TaskSupervisor s{{1, 10}};
  EXPECT_TRUE(RunOnce(s, true, true));
  EXPECT_FALSE(RunOnce(s, false, false));
  EXPECT_EQ(s.runs_since_check_in(SupervisedTask::kClutch), 1U);
  EXPECT_TRUE(RunOnce(s, true, false)) << "alive again once it checks in";
}

TEST(TaskSupervisor, AStrategyTaskThatMissesItsWindowStopsTheKickOnTheTenthRun) {
  TaskSupervisor s{{1, 10}};
  EXPECT_TRUE(RunOnce(s, true, true));  // run 0: the strategy ran
  for (int run = 1; run < 10; ++run) EXPECT_TRUE(RunOnce(s, true, false)) << "run " << run;
  EXPECT_FALSE(RunOnce(s, true, false)) << "run 10: due and not run";
  for (int run = 11; run < 100; ++run) EXPECT_FALSE(RunOnce(s, true, false)) << "run " << run;
  EXPECT_TRUE(RunOnce(s, true, true));
}

TEST(TaskSupervisor, ResetCountsEveryTaskAsJustCheckedIn) {
  TaskSupervisor s{{1, 10}};
  for (int run = 0; run < 20; ++run) RunOnce(s, false, false);
  EXPECT_FALSE(s.AllAlive());
  s.Reset();
  EXPECT_TRUE(s.AllAlive());
}

}  // namespace
}  // namespace dct::tcu
