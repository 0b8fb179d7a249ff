#include "server/ws/sim_pacer.hpp"

namespace drift::ws {

using State = SimPacer::State;
using Action = SimPacer::Action;

const char* to_string(State s) {
  switch (s) {
    case State::SettingUp: return "setting_up";
    case State::SettingUpPaused: return "setting_up_paused";
    case State::Playing: return "playing";
    case State::Stepping: return "stepping";
    case State::Paused: return "paused";
    case State::PausedStepping: return "paused_stepping";
  }
  return "paused";
}

SimPacer::Clock::duration SimPacer::period() const {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_ / speed_));
}

Action SimPacer::play(Clock::time_point now) {
  state_ = State::Playing;
  if (now < due_) return Action::Wait;
  state_ = State::Stepping;
  return Action::Step;
}

Action SimPacer::set_up(Clock::time_point now) {
  due_ = now;
  if (state_ == State::SettingUp) return play(now);
  if (state_ != State::SettingUpPaused) return Action::None;
  if (pending_steps_ > 0) {  // paused and stepped while it was set up
    --pending_steps_;
    state_ = State::PausedStepping;
    return Action::Step;
  }
  state_ = State::Paused;
  return Action::None;
}

void SimPacer::pause() {
  if (state_ == State::SettingUp) state_ = State::SettingUpPaused;
  else if (state_ == State::Playing) state_ = State::Paused;
  else if (state_ == State::Stepping) state_ = State::PausedStepping;
}

Action SimPacer::resume(Clock::time_point now) {
  if (!paused()) return Action::None;
  pending_steps_ = 0;
  due_ = now;
  if (state_ == State::SettingUpPaused) state_ = State::SettingUp;
  else if (state_ == State::PausedStepping) state_ = State::Stepping;
  else return play(now);
  return Action::None;
}

Action SimPacer::step() {
  if (state_ != State::Paused) {
    if (paused()) ++pending_steps_;
    return Action::None;
  }
  state_ = State::PausedStepping;
  return Action::Step;
}

Action SimPacer::set_speed(double speed, Clock::time_point now) {
  speed_ = speed;
  if (state_ != State::Playing) return Action::None;
  due_ = now;
  return play(now);
}

Action SimPacer::timer(Clock::time_point now) { return state_ == State::Playing ? play(now) : Action::None; }

Action SimPacer::stepped(Clock::time_point now) {
  if (state_ == State::PausedStepping) {
    if (pending_steps_ == 0) {
      state_ = State::Paused;
      return Action::None;
    }
    --pending_steps_;
    return Action::Step;
  }
  if (state_ != State::Stepping) return Action::None;
  // Frames keep to an absolute schedule; after a long step (a replan) it starts afresh
  // instead of rushing to catch up.
  due_ += period();
  if (due_ < now - period()) due_ = now;
  return play(now);
}

}  // namespace drift::ws
