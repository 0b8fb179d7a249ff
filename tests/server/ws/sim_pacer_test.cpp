// The simulation pacer's state machine on its own, with a clock the test moves: the
// transitions the WebSocket session relies on (docs/ws_protocol.md: pause, resume, step,
// set_speed while a run is set up, playing, paused or stepping).
#include "server/ws/sim_pacer.hpp"

#include <gtest/gtest.h>

namespace drift::ws {
namespace {

using State = SimPacer::State;
using Action = SimPacer::Action;
using Clock = SimPacer::Clock;
using std::chrono::milliseconds;

TEST(SimPacer, PlaysOnAnAbsoluteScheduleAtTheSpeedFactor) {
  SimPacer p(0.1, 2.0);  // a step each 50 ms
  const Clock::time_point t0{};
  EXPECT_EQ(p.state(), State::SettingUp);
  EXPECT_FALSE(p.ready());
  EXPECT_EQ(p.set_up(t0), Action::Step);
  EXPECT_EQ(p.state(), State::Stepping);
  // A step that took 10 ms: the next is due 50 ms after the first, not after this one ended.
  EXPECT_EQ(p.stepped(t0 + milliseconds(10)), Action::Wait);
  EXPECT_EQ(p.state(), State::Playing);
  EXPECT_EQ(p.due(), t0 + milliseconds(50));
  EXPECT_EQ(p.timer(t0 + milliseconds(49)), Action::Wait);  // early: wait on
  EXPECT_EQ(p.timer(t0 + milliseconds(50)), Action::Step);
  // A long step (a replan, 400 ms): the schedule starts afresh instead of rushing.
  EXPECT_EQ(p.stepped(t0 + milliseconds(450)), Action::Step);
  EXPECT_EQ(p.due(), t0 + milliseconds(450));
}

TEST(SimPacer, NeverRunsTwoStepsAtOnce) {
  SimPacer p(0.1, 1.0);
  const Clock::time_point t0{};
  ASSERT_EQ(p.set_up(t0), Action::Step);
  EXPECT_EQ(p.timer(t0 + milliseconds(500)), Action::None);        // a stale timer
  EXPECT_EQ(p.set_speed(10.0, t0 + milliseconds(1)), Action::None);  // applies from the next step
  EXPECT_EQ(p.stepped(t0 + milliseconds(2)), Action::Wait);
  EXPECT_EQ(p.due(), t0 + milliseconds(10));
  // Speeding up while waiting steps now.
  EXPECT_EQ(p.set_speed(20.0, t0 + milliseconds(3)), Action::Step);
}

TEST(SimPacer, StepsOneAtATimeWhilePausedAndQueuesTheRest) {
  SimPacer p(0.1, 1.0);
  const Clock::time_point t0{};
  ASSERT_EQ(p.set_up(t0), Action::Step);
  p.pause();  // while a step runs
  EXPECT_EQ(p.state(), State::PausedStepping);
  EXPECT_TRUE(p.paused());
  EXPECT_EQ(p.step(), Action::None);  // asked for while one runs: after it
  EXPECT_EQ(p.stepped(t0), Action::Step);
  EXPECT_EQ(p.state(), State::PausedStepping);
  EXPECT_EQ(p.stepped(t0), Action::None);
  EXPECT_EQ(p.state(), State::Paused);
  EXPECT_EQ(p.timer(t0 + milliseconds(500)), Action::None);  // paused: no time-driven step
  EXPECT_EQ(p.step(), Action::Step);
  EXPECT_EQ(p.stepped(t0), Action::None);
  EXPECT_EQ(p.resume(t0 + milliseconds(7)), Action::Step);
  EXPECT_EQ(p.state(), State::Stepping);
}

TEST(SimPacer, PauseAndStepWhileSetUpTakeEffectWhenReady) {
  SimPacer p(0.1, 1.0);
  const Clock::time_point t0{};
  p.pause();
  EXPECT_EQ(p.state(), State::SettingUpPaused);
  EXPECT_EQ(p.step(), Action::None);
  EXPECT_EQ(p.set_up(t0), Action::Step);  // the step asked for meanwhile
  EXPECT_EQ(p.state(), State::PausedStepping);
  EXPECT_EQ(p.stepped(t0), Action::None);
  EXPECT_EQ(p.state(), State::Paused);

  SimPacer q(0.1, 1.0);
  q.pause();
  EXPECT_EQ(q.resume(t0), Action::None);  // not ready yet
  EXPECT_EQ(q.state(), State::SettingUp);
  EXPECT_EQ(q.set_up(t0), Action::Step);
}

TEST(SimPacer, ResumeDropsStepsAskedForWhilePaused) {
  SimPacer p(0.1, 1.0);
  const Clock::time_point t0{};
  ASSERT_EQ(p.set_up(t0), Action::Step);
  p.pause();
  EXPECT_EQ(p.step(), Action::None);
  EXPECT_EQ(p.step(), Action::None);
  EXPECT_EQ(p.resume(t0 + milliseconds(20)), Action::None);  // the running step goes on
  EXPECT_EQ(p.state(), State::Stepping);
  EXPECT_EQ(p.stepped(t0 + milliseconds(30)), Action::Wait);  // playing, not two queued steps
  EXPECT_EQ(p.due(), t0 + milliseconds(120));
}

}  // namespace
}  // namespace drift::ws
