// The mappings of MracTuning's robustness fields (job.proto: ObjectiveTerms, Requirement,
// PlantVariant, Aggregation, Adaptation) to the domain's, with the defaults job.proto states.
// Errors name the field below the message, e.g. "bound: ..."; the caller prefixes its path.
#pragma once

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "worker/control/adaptation.h"
#include "worker/robot/variant.h"
#include "worker/sim/objective.h"
#include "worker/sim/tuning.h"

namespace pumatune::problems {

// Unset: J alone (tracking 1). Ranges are sim::ValidateObjectiveWeights's.
sim::ObjectiveWeights TermsFromProto(const v1::ObjectiveTerms& terms);

// An UNSPECIFIED or unknown kind is an error named "kind"; ranges as sim::ValidateRequirement.
absl::StatusOr<sim::Requirement> RequirementFromProto(const v1::Requirement& requirement);

// Unset scales: 1. Ranges are robot::ValidatePlantVariant's.
robot::PlantVariant PlantVariantFromProto(const v1::PlantVariant& variant);
v1::PlantVariant PlantVariantToProto(const robot::PlantVariant& variant);

// UNSPECIFIED is the mean.
absl::StatusOr<sim::Aggregation> AggregationFromProto(v1::Aggregation aggregation);

// With `project` and no boxes, Kp >= 0 and Kv >= 0. An unknown or repeated gain name is an error
// named "boxes[j].gain"; ranges as control::ValidateAdaptationOptions.
absl::StatusOr<control::AdaptationOptions> AdaptationFromProto(const v1::Adaptation& adaptation);

}  // namespace pumatune::problems
