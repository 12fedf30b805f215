#include "worker/robot/variant.h"

#include <cassert>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pumatune::robot {
namespace {

constexpr double kMaxPayloadKg = 50;
constexpr double kMaxPayloadOffset = 1;  // m
constexpr double kMaxScale = 10;

// OK if 0 < value <= kMaxScale (NaN fails).
absl::Status ValidateScale(const char* field, double value) {
  if (value > 0 && value <= kMaxScale) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: must be in (0, %g], got %g", field, kMaxScale, value));
}

}  // namespace

absl::Status ValidatePlantVariant(const PlantVariant& v) {
  if (!(v.payload_kg >= 0 && v.payload_kg <= kMaxPayloadKg)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("payload_kg: must be in [0, %g] kg, got %g", kMaxPayloadKg, v.payload_kg));
  }
  // The norm of a vector with a NaN is NaN, with an infinity infinite: both fail.
  if (!(v.payload_offset.norm() <= kMaxPayloadOffset)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "payload_offset: must have |.| <= %g m, got (%g, %g, %g)", kMaxPayloadOffset,
        v.payload_offset.x(), v.payload_offset.y(), v.payload_offset.z()));
  }
  if (absl::Status s = ValidateScale("friction_scale", v.friction_scale); !s.ok()) return s;
  return ValidateScale("inertia_scale", v.inertia_scale);
}

Model ApplyVariant(const Model& nominal, const PlantVariant& v) {
  assert(ValidatePlantVariant(v).ok());
  Model model = nominal;

  // M(q) and C(q, qd) qd + g(q) are linear in (mass, h, I_O): scaling all of them by s scales
  // both by s, and the closed form stays valid with its output scaled.
  const double s = v.inertia_scale;
  if (s != 1) {
    for (int i = 0; i < kDof; ++i) {
      model.mass_[i] *= s;
      model.h_[i] *= s;
      model.I_O_[i] *= s;
    }
    model.rigid_body_scale_ *= s;
  }

  const double k = v.friction_scale;
  if (k != 1) {
    model.b_ *= k;
    model.tau_c_pos_ *= k;
    model.tau_c_neg_ *= k;
  }

  if (v.payload_kg > 0) {
    // A point mass m at c in body 6's frame: first moment m c, and about body 6's origin the
    // inertia −m [c]×[c]× = m (cᵀc 1 − c cᵀ) (parallel-axis theorem, no inertia about its COM).
    const double m = v.payload_kg;
    const Vector3 c = model.tool_.R * v.payload_offset + model.tool_.p;
    model.mass_[kDof - 1] += m;
    model.h_[kDof - 1] += m * c;
    model.I_O_[kDof - 1] += m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    // Body 6's inertia no longer a multiple of the table's: the generic CRBA and RNEA.
    model.closed_form_ = nullptr;
    model.rigid_body_scale_ = 1;
  }
  return model;
}

std::string PlantVariantName(const PlantVariant& v) {
  std::vector<std::string> parts;
  if (v.payload_kg > 0) {
    std::string payload = absl::StrFormat("payload %g kg", v.payload_kg);
    if (!v.payload_offset.isZero(0)) {
      absl::StrAppendFormat(&payload, " at (%g, %g, %g) m", v.payload_offset.x(),
                            v.payload_offset.y(), v.payload_offset.z());
    }
    parts.push_back(std::move(payload));
  }
  if (v.friction_scale != 1) parts.push_back(absl::StrFormat("friction x%g", v.friction_scale));
  if (v.inertia_scale != 1) parts.push_back(absl::StrFormat("inertia x%g", v.inertia_scale));
  return parts.empty() ? "nominal" : absl::StrJoin(parts, ", ");
}

}  // namespace pumatune::robot
