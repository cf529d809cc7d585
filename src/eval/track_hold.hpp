#pragma once
/// @file track_hold.hpp
/// The perception side of the closed-loop stack: a track hold-over between the simulator's
/// snapshot and the planner. The planner keeps no memory of agents between cycles, so a vehicle
/// missing from one snapshot (a perception drop-out, FaultInjection::drop_probability) would be
/// planned through. A tracker holds such a track: while a vehicle is missing for at most
/// `hold_cycles` planning instants, its last seen state is predicted on at constant velocity
/// along the lane (the road runs along +x: x advances by the longitudinal speed, y is kept,
/// heading along the lane) and handed to the planner as if it were seen. A track is forgotten
/// after the hold-over, when its prediction leaves the sensor's field of view (its absence is
/// then explained: it drove out of range), or when the prediction overlaps the ego (the
/// planner rejects an agent overlapping the ego, so keeping it would turn every later cycle
/// into an invalid input; what it predicts, contact, cannot be planned around anyway).
/// A vehicle that is seen again replaces its held copy.

#include <vector>

#include "asvp/sim/simulator.hpp"

namespace asvp::eval::detail {

/// The ego footprint a held prediction must not overlap (the planner's ego box).
struct EgoFootprint {
  double length = 0.0; ///< [m] (<= 0: no overlap check)
  double width = 0.0;  ///< [m]
};

class TrackHold {
public:
  /// `hold_cycles` <= 0: no memory (the snapshot's agents only).
  explicit TrackHold(int hold_cycles) : hold_cycles_(hold_cycles) {}

  /// Takes the agents of `snapshot` and returns in `out` (overwritten) what the planner gets:
  /// the snapshot's agents in their order, then the held predictions in id order.
  /// Deterministic: a pure function of the snapshots seen so far.
  void update(const sim::SimSnapshot& snapshot, const EgoFootprint& ego, std::vector<sim::PerceivedVehicle>& out);

  /// Tracks currently held (missing but predicted).
  [[nodiscard]] int held() const { return held_; }

private:
  struct Track {
    sim::PerceivedVehicle last; ///< As last seen.
    double seen_at = 0.0;       ///< When [s].
    int missing = 0;            ///< Planning instants since then.
  };
  int hold_cycles_;
  int held_ = 0;
  std::vector<Track> tracks_;   ///< Sorted by id, one per id.
  std::vector<Track> next_;     ///< Scratch of update() (storage kept).
};

}  // namespace asvp::eval::detail
