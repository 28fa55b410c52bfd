#pragma once

// The evaluation of a simulated insertion on its deformed geometry G_D (the paper's evaluate()
// of Algorithm 1; docs/planning-static.md): how it ended, the distance from the needle to the
// target's moved centre (what the Haystack algorithm tracks) and f on G_D.

#include "plugins/planning/candidate_evaluator.h"
#include "plugins/planning/cost_terms.h"

namespace haystack::planning {

/// Turns a simulated insertion into an Evaluation:
/// - failure (or no needle) → kFailed, the reason;
/// - C the static target's centre, C_D the deformed target's; E_D the point of the needle's
///   polyline nearest C_D, distance_to_centre = |E_D - C_D|; the tip its last point;
/// - hit_bone → kHitObstacle; a bone, or a vessel or an organ of G_D, within needle_radius of the
///   polyline → kHitObstacle, "crossed <name> at (x, y, z) mm" (the first along the needle);
/// - else kReachedTarget when the tip is inside the deformed target, kMissedTarget otherwise;
/// - terms on G_D: f1, f2 from the polyline's distances (as in the static costs), f3 from the
///   ablation ellipsoid centred at the tip along the last segment, covering the deformed target
///   grown by the margin; total = Eq. 1 when the target was reached, else 1 (the terms are kept
///   for information).
/// Only the deformed surfaces whose bounding box comes within reach of the needle's are indexed,
/// so that an evaluation costs about a millisecond on DS1 (docs/planning-static.md).
Evaluation evaluateDeformed(const SimulatedInsertion& insertion,
                            const StaticEnvironment& environment);

}  // namespace haystack::planning
