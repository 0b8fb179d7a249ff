#pragma once
// Prediction from sensing: the robot sees movers (people, vehicles, scripted obstacles)
// within its sensor range and line of sight, and predicts each from its own sightings, not
// from the mover's script: a constant velocity fitted by least squares to the last half second of
// sightings, a track that stops where the roadway ends (a miner in a roadway keeps to the
// roadway), and an uncertainty that grows with the time ahead and inflates each predicted
// disc. Shapes are covered by discs: one for a person, three along a vehicle.
#include <map>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/robot/footprint.hpp"

namespace drift {

// What the DWA and the safety layer check: a disc and where it will be.
struct PredictedDisc {
  int source = 0;              // the mover's id
  Point2 now;                  // where it is now [m]
  double radius_now = 0.0;     // [m]
  Point2 velocity;             // its motion now, as seen [m/s]
  std::vector<Point2> at;      // at step k (k = 0 is one period from now) [m]
  std::vector<double> radius;  // at step k, grown by the uncertainty [m]
};

// One sighting of a mover: a disc, or a rectangle (vehicles) about its pose.
struct Sighting {
  int id = 0;
  double t = 0.0;  // [s]
  Pose2 pose;
  bool rectangle = false;
  double radius = 0.0;               // discs [m]
  double length = 0.0, width = 0.0;  // rectangles [m]
};

// The discs covering a sighting's shape at a pose (centre, radius).
std::vector<std::pair<Point2, double>> covering_discs(const Sighting& s, Pose2 at);
// The points of its outline a sensor may see it by (a vehicle's bumper out of a side
// roadway before its middle): a rectangle's corners and the middles of its sides, eight
// points round a disc.
std::vector<Point2> outline_points(const Sighting& s);

struct PredictionParams {
  double history = 0.5;        // the velocity is fitted to the sightings of this last [s]
  double growth = 0.1;         // the uncertainty grows this much per second ahead [m/s]
  double max_growth = 0.6;     // and at most this [m]
  double forget = 2.0;         // a mover unseen this long is dropped [s]
  bool keep_to_roadway = true; // a predicted track stops where its leading edge leaves the
                               // free cells
  double room = 0.25;          // people and vehicles get this much room beyond the robot's
                               // margin: every predicted disc is this much bigger [m]
  void validate() const;       // throws EngineError(InvalidArgument)
};

class MoverTracker {
 public:
  void observe(const Sighting& s);
  // The movers seen within `forget` of now, predicted over `steps` periods of dt.
  std::vector<PredictedDisc> predict(double now, int steps, double dt, const PredictionParams& p,
                                     const OccupancyGrid* world) const;
  std::size_t tracked() const { return tracks_.size(); }

 private:
  std::map<int, std::vector<Sighting>> tracks_;  // by id, oldest first
};

// Every disc (now and ahead) made `by` bigger [m].
void inflate(std::vector<PredictedDisc>& discs, double by);

// Discs that stay where they are now (the classic controller's frozen view), or move along
// a known future (an oracle's), as predictions.
PredictedDisc frozen_disc(int source, Point2 at, double radius, int steps);

// The one rule for a mover the robot is already within `margin` of (the room round people
// and vehicles is bigger than the robot's margin): it is checked at its present size, and a
// point counts against it only when the centres come closer than they are now (gaps are 0
// once shapes meet). Returns that centre distance, less a hair, or infinity when the robot
// is not that near (then every point within the margin counts).
double closer_than(const Footprint& footprint, Pose2 here, const PredictedDisc& d, double margin);
// The same rule for a disc at `centre` of `radius` now.
double closer_than(const Footprint& footprint, Pose2 here, Point2 centre, double radius, double margin);

}  // namespace drift
