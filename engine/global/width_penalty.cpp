#include "engine/global/width_penalty.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/engine_error.hpp"

namespace drift {

void WidthPenaltyParams::validate() const {
  if (!std::isfinite(reference_width_m) || reference_width_m <= 0.0) {
    throw EngineError(ErrorCode::InvalidArgument, "reference_width_m must be > 0 [m]");
  }
  if (!std::isfinite(max_penalty) || max_penalty <= 0.0 || max_penalty > kPenaltyLimit) {
    throw EngineError(ErrorCode::InvalidArgument, "max_penalty must be in (0, 8]");
  }
}

namespace {

std::uint16_t rounded(double v) { return static_cast<std::uint16_t>(std::round(v / kPenaltyStep)); }

// P(n) from W(n) and o(n), in steps.
std::uint16_t width_term(float w, float o, const WidthPenaltyParams& params) {
  if (w <= 0.0f) return rounded(params.max_penalty);
  const double centring = 2.0 * o / w;
  const double narrowness = std::max(0.0, params.reference_width_m / w - 1.0);
  return rounded(std::clamp(centring + narrowness, 0.0, params.max_penalty));
}

// The room to turn where the clearance is c, added to p.
struct TurningRoom {
  double inner, outer, margin, half_diagonal;
  bool applies() const { return outer - inner >= 1e-6; }
  std::uint16_t add(std::uint16_t p, float c, const WidthPenaltyParams& params) const {
    const double t = std::clamp((outer + margin - (c - half_diagonal)) / (outer - inner), 0.0, 1.0);
    return t <= 0.0 ? p : rounded(std::min(penalty_of(p) + t, params.max_penalty));
  }
};

TurningRoom turning_room(const DistanceField& clearance, const Footprint& footprint, double margin) {
  return {footprint.inscribed_radius(), footprint.circumscribed_radius(), margin,
          std::numbers::sqrt2 * 0.5 * clearance.resolution()};
}

}  // namespace

PenaltySteps width_penalty(const RoadwayWidth& width, const WidthPenaltyParams& params) {
  params.validate();
  // Non-free cells (W = 0) get P_max, the fill: only the tiles of free cells are stored.
  PenaltySteps p(width.width(), width.height(), rounded(params.max_penalty));
  width.chords().for_each_stored_cell([&](Cell c, std::uint32_t) {
    p.set(c, width_term(width.width_at(c), width.centre_offset_at(c), params));
  });
  return p;
}

void add_turning_room_penalty(PenaltySteps& penalty, const DistanceField& clearance, const Footprint& footprint,
                              double margin, const WidthPenaltyParams& params) {
  const TurningRoom room = turning_room(clearance, footprint, margin);
  if (!room.applies()) return;
  // Off the free cells the clearance is 0 and the penalty already P_max.
  clearance.values().for_each_stored_cell([&](Cell c, float v) { penalty.set(c, room.add(penalty.at(c), v, params)); });
}

void update_penalty(PenaltySteps& penalty, const RoadwayWidth& width, const DistanceField& clearance,
                    const Footprint& footprint, double margin, const WidthPenaltyParams& params,
                    std::span<const Cell> cells) {
  const TurningRoom room = turning_room(clearance, footprint, margin);
  for (const Cell c : cells) {
    const std::uint16_t p = width_term(width.width_at(c), width.centre_offset_at(c), params);
    penalty.set(c, room.applies() ? room.add(p, clearance.at(c), params) : p);
  }
}

}  // namespace drift
