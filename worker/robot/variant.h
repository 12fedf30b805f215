// Plant variations of a robot model for robust tuning: a point payload at the flange, and
// uniform scales of the friction and of the link inertias. SI units: kg, m.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "worker/robot/model.h"

namespace pumatune::robot {

struct PlantVariant {
  double payload_kg = 0;                     // point mass at the flange, kg, in [0, 50]
  Vector3 payload_offset = Vector3::Zero();  // its position in the flange (tool) frame, m, |.| <= 1
  double friction_scale = 1;                 // scales b, tau_c_pos, tau_c_neg; in (0, 10]
  // Scales every link's mass, first moment h and rotational inertia I_O (not the armature Im);
  // in (0, 10].
  double inertia_scale = 1;
};

// OK, or INVALID_ARGUMENT naming the field (payload_kg, payload_offset, friction_scale,
// inertia_scale) and the value, e.g. "payload_kg: must be in [0, 50] kg, got -1". NaN fails.
absl::Status ValidatePlantVariant(const PlantVariant& v);

// The varied model; `v` must be valid (ValidatePlantVariant). With s = inertia_scale, every body's
// mass, h and I_O are multiplied by s, then the payload m at c = tool · payload_offset in body 6's
// frame is added as a point mass:
//   mass_6 += m,  h_6 += m c,  I_O6 += m (cᵀc 1 − c cᵀ)   (parallel axis about body 6's origin);
// b, tau_c_pos and tau_c_neg are multiplied by friction_scale. Without a payload the varied model
// keeps the nominal's closed form, with rigid_body_scale multiplied by s (M and C qd + g are
// linear in the inertias); with one it has none, and ForwardDynamics runs the generic CRBA and
// RNEA. The name stays the table's. The nominal variant returns `nominal` unchanged. With
// BuildModel, ApplyVariant is the only writer of a Model's state (model.h).
Model ApplyVariant(const Model& nominal, const PlantVariant& v);

// A short label for tables: "nominal", or the parts that differ from it, e.g. "payload 2.5 kg",
// "payload 1.25 kg at (0, 0, 0.05) m, friction x0.8", "inertia x1.1".
std::string PlantVariantName(const PlantVariant& v);

}  // namespace pumatune::robot
