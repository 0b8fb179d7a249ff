#pragma once
// When a WebSocket session steps its simulation (docs/web_states.md's session side): in real
// time at the client's speed factor on an absolute schedule while playing; one step per
// "step" command while paused; never two steps at once; nothing while it is set up. A state
// machine over explicit states, fed the session's events; it answers what to do next. No
// sockets or threads: the session runs the steps and the timer.
#include <chrono>

namespace drift::ws {

class SimPacer {
 public:
  using Clock = std::chrono::steady_clock;
  enum class State {
    SettingUp,        // the run is being set up on a worker
    SettingUpPaused,  // ... and the client paused it meanwhile
    Playing,          // waiting for the next step's time
    Stepping,         // a step runs, playing
    Paused,
    PausedStepping,   // a step asked for while paused runs
  };
  enum class Action { None, Step, Wait };  // Wait: until due()

  SimPacer(double period_s, double speed) : period_s_(period_s), speed_(speed) {}

  State state() const { return state_; }
  bool paused() const { return state_ == State::SettingUpPaused || state_ == State::Paused || state_ == State::PausedStepping; }
  bool ready() const { return state_ != State::SettingUp && state_ != State::SettingUpPaused; }
  Clock::time_point due() const { return due_; }

  // The events.
  Action set_up(Clock::time_point now);  // the run is ready to step
  void pause();
  Action resume(Clock::time_point now);
  Action step();  // only while paused; steps asked for while one runs follow it
  Action set_speed(double speed, Clock::time_point now);
  Action timer(Clock::time_point now);  // the time of due() came
  Action stepped(Clock::time_point now);  // a step that did not end the run is over

 private:
  Clock::duration period() const;
  Action play(Clock::time_point now);  // Playing: step now or wait

  State state_ = State::SettingUp;
  double period_s_, speed_;
  int pending_steps_ = 0;
  Clock::time_point due_;
};

const char* to_string(SimPacer::State s);

}  // namespace drift::ws
