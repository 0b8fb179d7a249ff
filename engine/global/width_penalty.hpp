#pragma once
// The roadway width penalty P(n) of paper 2.3, from the width information W(n) and the
// centre offset o(n) of RoadwayWidth:
//
//   P(n) = 2 o(n) / W(n)  +  max(0, W_ref / W(n) - 1),   clamped to [0, P_max]
//
// The first term is 0 on the roadway centre and 1 against a wall (the path should keep to
// the centre); the second is 0 where the roadway is at least W_ref wide and grows as it
// narrows (the path should prefer spacious roadways). Non-free cells get P_max.
// Values are rounded to steps of kPenaltyStep and kept as that many steps, 16 bits a cell
// (a float a cell was 0.8 GB at 200 M cells); penalty_of reads one back exactly. They are
// kept in tiles (tiled_field.hpp) whose fill is P_max: tiles without free cells are not
// stored.
#include <cstdint>
#include <span>

#include "engine/core/tiled_field.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/roadway_width.hpp"
#include "engine/robot/footprint.hpp"

namespace drift {

inline constexpr float kPenaltyStep = 1.0f / 8192.0f;
inline constexpr float kPenaltyLimit = 65535.0f * kPenaltyStep;  // about 8
using PenaltySteps = TiledField<std::uint16_t>;  // P(n) of each cell, in steps of kPenaltyStep
inline float penalty_of(std::uint16_t steps) { return static_cast<float>(steps) * kPenaltyStep; }

struct WidthPenaltyParams {
  double reference_width_m = 4.0;  // W_ref: the usual roadway width [m]
  double max_penalty = 4.0;        // P_max [-], at most kPenaltyLimit
  void validate() const;           // throws EngineError(InvalidArgument)
};

PenaltySteps width_penalty(const RoadwayWidth& width, const WidthPenaltyParams& params);

// Room to turn: where the clearance is below the footprint's circumscribed radius plus the
// margin, the chassis cannot turn on the spot; adds
//   t(n) = clamp((R_c + margin - c(n)) / (R_c - R_i), 0, 1)
// to P(n) (c(n) the clearance less half a cell diagonal, R_i / R_c the inscribed and
// circumscribed radii), clamped to P_max, so routes prefer room to turn. 0 for a circle.
void add_turning_room_penalty(PenaltySteps& penalty, const DistanceField& clearance, const Footprint& footprint,
                              double margin, const WidthPenaltyParams& params);

// Both terms again for the cells listed, as width_penalty and then
// add_turning_room_penalty give them: for a change of W, o or the clearance there.
void update_penalty(PenaltySteps& penalty, const RoadwayWidth& width, const DistanceField& clearance,
                    const Footprint& footprint, double margin, const WidthPenaltyParams& params,
                    std::span<const Cell> cells);

// The cost of a step of step_m [m] from a to b with the width penalty in g (WidthTerm::InCost):
// symmetric in a and b, and never below the step's length.
inline double width_step_cost(double step_m, float penalty_a, float penalty_b, double lambda) {
  return step_m * (1.0 + lambda * 0.5 * (static_cast<double>(penalty_a) + penalty_b));
}

}  // namespace drift
