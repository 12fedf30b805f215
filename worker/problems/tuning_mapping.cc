#include "worker/problems/tuning_mapping.h"

#include <algorithm>
#include <array>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace pumatune::problems {

sim::ObjectiveWeights TermsFromProto(const v1::ObjectiveTerms& terms) {
  sim::ObjectiveWeights w;
  if (terms.has_tracking()) w.tracking = terms.tracking();
  w.effort = terms.effort();
  w.torque_rate = terms.torque_rate();
  w.saturation = terms.saturation();
  return w;
}

absl::StatusOr<sim::Requirement> RequirementFromProto(const v1::Requirement& requirement) {
  sim::Requirement r;
  switch (requirement.kind()) {
    case v1::REQUIREMENT_KIND_OVERSHOOT:
      r.kind = sim::RequirementKind::kOvershoot;
      break;
    case v1::REQUIREMENT_KIND_SETTLING_TIME:
      r.kind = sim::RequirementKind::kSettlingTime;
      break;
    case v1::REQUIREMENT_KIND_PEAK_TORQUE:
      r.kind = sim::RequirementKind::kPeakTorque;
      break;
    case v1::REQUIREMENT_KIND_FINAL_ERROR:
      r.kind = sim::RequirementKind::kFinalError;
      break;
    case v1::REQUIREMENT_KIND_UNSPECIFIED:
      return absl::InvalidArgumentError(
          "kind: must be set (overshoot, settling_time, peak_torque or final_error)");
    default:
      return absl::InvalidArgumentError(absl::StrCat("kind: unknown value ", requirement.kind()));
  }
  r.bound = requirement.bound();
  r.hard = !requirement.soft();
  if (requirement.has_weight()) r.weight = requirement.weight();
  return r;
}

robot::PlantVariant PlantVariantFromProto(const v1::PlantVariant& variant) {
  robot::PlantVariant v;
  v.payload_kg = variant.payload_kg();
  v.payload_offset = robot::Vector3(variant.payload_offset_m().x(), variant.payload_offset_m().y(),
                                    variant.payload_offset_m().z());
  if (variant.has_friction_scale()) v.friction_scale = variant.friction_scale();
  if (variant.has_inertia_scale()) v.inertia_scale = variant.inertia_scale();
  return v;
}

v1::PlantVariant PlantVariantToProto(const robot::PlantVariant& v) {
  v1::PlantVariant variant;
  variant.set_payload_kg(v.payload_kg);
  variant.mutable_payload_offset_m()->set_x(v.payload_offset.x());
  variant.mutable_payload_offset_m()->set_y(v.payload_offset.y());
  variant.mutable_payload_offset_m()->set_z(v.payload_offset.z());
  variant.set_friction_scale(v.friction_scale);
  variant.set_inertia_scale(v.inertia_scale);
  return variant;
}

absl::StatusOr<sim::Aggregation> AggregationFromProto(v1::Aggregation aggregation) {
  switch (aggregation) {
    case v1::AGGREGATION_UNSPECIFIED:
    case v1::AGGREGATION_MEAN:
      return sim::Aggregation::kMean;
    case v1::AGGREGATION_WORST:
      return sim::Aggregation::kWorst;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown value ", aggregation));
  }
}

absl::StatusOr<control::AdaptationOptions> AdaptationFromProto(const v1::Adaptation& adaptation) {
  control::AdaptationOptions options;
  options.sigma = adaptation.sigma();
  options.project = adaptation.project();
  options.freeze_on_saturation = adaptation.freeze_on_saturation();
  if (options.project && adaptation.boxes().empty()) {
    options.lo[control::kKp] = 0;
    options.lo[control::kKv] = 0;
  }
  std::array<bool, control::kGainCount> seen{};
  for (int j = 0; j < adaptation.boxes_size(); ++j) {
    const v1::GainBox& box = adaptation.boxes(j);
    const auto* name =
        std::find(control::kGainNames.begin(), control::kGainNames.end(), box.gain());
    const int k = static_cast<int>(name - control::kGainNames.begin());
    if (name == control::kGainNames.end() || seen[k]) {
      return absl::InvalidArgumentError(absl::StrCat(
          "boxes[", j, "].gain: ", name == control::kGainNames.end() ? "unknown" : "repeated",
          " gain '", box.gain(), "'; expected one each of ",
          absl::StrJoin(control::kGainNames, ", ")));
    }
    seen[k] = true;
    if (box.has_lo()) options.lo[k] = box.lo();
    if (box.has_hi()) options.hi[k] = box.hi();
  }
  return options;
}

}  // namespace pumatune::problems
