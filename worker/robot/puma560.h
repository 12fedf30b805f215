// The two PUMA 560 parameter sets of SPEC section 1, selected by name.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "worker/robot/model.h"

namespace pumatune::robot {

inline constexpr absl::string_view kPuma560Akb = "puma560-akb";  // the paper's model, the default
inline constexpr absl::string_view kPuma560Rtb = "puma560-rtb";

// Armstrong, Khatib & Burdick 1986 (the source of the paper's Tables 1–4), modified DH, base
// 0.6718 m above the floor, Table 4 gear ratios and limits, Corke's viscous friction, and
// tanh-smoothed Coulomb friction with w_s = 0.02 rad/s (SPEC 1.1).
ModelDescription Puma560Akb();

// Corke's Robotics Toolbox Puma560 (Corke & Armstrong-Hélouvry 1994), standard DH, base at 0,
// asymmetric ideal Coulomb friction (SPEC 1.2).
ModelDescription Puma560Rtb();

// The model named `name` (kPuma560Akb or kPuma560Rtb); INVALID_ARGUMENT for any other name.
absl::StatusOr<Model> MakeModel(absl::string_view name, const Features& features = {});

// The names MakeModel accepts.
std::vector<absl::string_view> ModelNames();

// Named poses of SPEC 1.2, rad.
Vector6 Qz();  // zero angles
Vector6 Qr();  // ready: (0, π/2, −π/2, 0, 0, 0)
Vector6 Qs();  // stretch: (0, 0, −π/2, 0, 0, 0)
Vector6 Qn();  // nominal: (0, π/4, π, 0, π/4, 0)

}  // namespace pumatune::robot
