#include "engine/local/prediction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace drift {
namespace {

// A vehicle (4 m x 2 m) seen every 0.1 s driving at `speed` and turning at `rate`, from the
// origin heading along +x; its pose at time t.
Pose2 turning(double speed, double rate, double t) {
  if (std::abs(rate) < 1e-12) return {speed * t, 0.0, 0.0};
  return {speed / rate * std::sin(rate * t), speed / rate * (1.0 - std::cos(rate * t)), rate * t};
}

Sighting seen(double t, Pose2 pose) {
  Sighting s;
  s.id = 7;
  s.t = t;
  s.pose = pose;
  s.rectangle = true;
  s.length = 4.0;
  s.width = 2.0;
  return s;
}

TEST(Prediction, AVehicleSwingingRoundKeepsSwingingAndAStraightOneGoesStraight) {
  // A vehicle swinging out of a side roadway at 0.5 rad/s and 2 m/s: a second ahead, the
  // constant-turn-rate track is where it will be; the straight one would be 0.5 m out.
  PredictionParams p;
  p.growth = 0.0;
  for (const double rate : {0.5, 0.0}) {
    MoverTracker tracker;
    for (int k = 0; k <= 10; ++k) tracker.observe(seen(0.1 * k, turning(2.0, rate, 0.1 * k)));
    const std::vector<PredictedDisc> discs = tracker.predict(1.0, 20, 0.1, p, nullptr);
    ASSERT_EQ(discs.size(), 3u);  // three discs along the body
    const PredictedDisc& middle = discs[1];
    const Pose2 truth = turning(2.0, rate, 2.0);  // step 9 is 1 s after the last sighting
    const Pose2 straight{turning(2.0, rate, 1.0).x + 2.0 * std::cos(rate) * 1.0,
                         turning(2.0, rate, 1.0).y + 2.0 * std::sin(rate) * 1.0, 0.0};
    const Point2 at = middle.at[9];
    EXPECT_LT(std::hypot(at.x - truth.x, at.y - truth.y), 0.1) << "rate " << rate;
    if (rate > 0.0) {
      EXPECT_GT(std::hypot(at.x - straight.x, at.y - straight.y), 0.4);
    }
  }
}

TEST(Prediction, AMoverSeenStandingIsPredictedNoBiggerThanItIs) {
  // A parked vehicle's discs do not swell over the look-ahead (that would close the roadway
  // past it); a moving one's do.
  PredictionParams p;
  MoverTracker parked, driving;
  for (int k = 0; k <= 10; ++k) {
    parked.observe(seen(0.1 * k, {5, 5, 0}));
    driving.observe(seen(0.1 * k, turning(2.0, 0.0, 0.1 * k)));
  }
  const PredictedDisc still = parked.predict(1.0, 30, 0.1, p, nullptr)[1];
  const PredictedDisc moving = driving.predict(1.0, 30, 0.1, p, nullptr)[1];
  EXPECT_DOUBLE_EQ(still.radius.back(), still.radius_now);
  EXPECT_GT(moving.radius.back(), moving.radius_now + 0.2);
}

}  // namespace
}  // namespace drift
