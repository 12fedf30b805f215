// The built-in paths of a path job (SPEC 6, paper Fig. 21): flange positions in the world frame
// along a circle, a line or a figure-eight in the vertical y-z plane through the start, and the
// start configurations they are planned from. Units: m, rad.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "worker/robot/types.h"

namespace pumatune::path {

using robot::Vector3;
using robot::Vector6;

enum class Shape { kCircle, kLine, kFigure8 };

// "circle", "line" or "figure8"; INVALID_ARGUMENT listing the names otherwise.
absl::StatusOr<Shape> ParseShape(absl::string_view name);
std::string ShapeName(Shape shape);

// The n points p(s_k), s_k = k / n, k = 1..n, of a built-in shape through p0 in the vertical y-z
// plane, r = size (m), as job.proto's PathShape defines:
//   circle   p(s) = p0 + r (cos 2πs − 1) ŷ + r sin 2πs ẑ            (ends at p0)
//   line     p(s) = p0 − r s ŷ
//   figure8  p(s) = p0 + r sin 2πs ŷ + r sin 2πs cos 2πs ẑ         (ends at p0)
std::vector<Vector3> BuiltinPath(Shape shape, const Vector3& p0, double size, int n);

// The start configuration of a path on `model` (robot::kPuma560Akb or kPuma560Rtb), with the
// elbow bent by 90°, far from the shoulder and elbow singularities, and the built-in shapes of
// size 0.1 m inside the workspace and the joint limits:
//   "puma560-akb": qz, where the paper's scenarios start (§V), upper arm level and forearm up,
//     the flange at (0.41, 0.15, 1.10) m. Tuned gains carry the feed-forward Mp·θd fitted to θd
//     near qz, so they track a path from qz, while from a pose far from it they can diverge at
//     once (worker/path/README.md, "Path planning").
//   "puma560-rtb": the nominal pose qn of SPEC 1.2, (0, π/4, π, 0, π/4, 0) with q3 = −π to stay
//     inside its joint limits (its qz is the arm stretched upwards, singular).
// INVALID_ARGUMENT for another name.
absl::StatusOr<Vector6> DefaultStart(absl::string_view model);

}  // namespace pumatune::path
