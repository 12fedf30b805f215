#include "worker/path/shapes.h"

#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "worker/robot/puma560.h"

namespace pumatune::path {

absl::StatusOr<Shape> ParseShape(absl::string_view name) {
  if (name == "circle") return Shape::kCircle;
  if (name == "line") return Shape::kLine;
  if (name == "figure8") return Shape::kFigure8;
  return absl::InvalidArgumentError(
      absl::StrCat("shape: unknown '", name, "'; expected one of circle, line, figure8"));
}

std::string ShapeName(Shape shape) {
  switch (shape) {
    case Shape::kCircle:
      return "circle";
    case Shape::kLine:
      return "line";
    case Shape::kFigure8:
      return "figure8";
  }
  return "unknown";
}

std::vector<Vector3> BuiltinPath(Shape shape, const Vector3& p0, double size, int n) {
  const double r = size;
  std::vector<Vector3> points;
  points.reserve(n > 0 ? n : 0);
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    const double c = std::cos(2 * std::numbers::pi * s), sn = std::sin(2 * std::numbers::pi * s);
    double dy = 0, dz = 0;
    switch (shape) {
      case Shape::kCircle:
        dy = r * (c - 1);
        dz = r * sn;
        break;
      case Shape::kLine:
        dy = -r * s;
        break;
      case Shape::kFigure8:
        dy = r * sn;
        dz = r * sn * c;
        break;
    }
    points.push_back(p0 + Vector3(0, dy, dz));
  }
  return points;
}

absl::StatusOr<Vector6> DefaultStart(absl::string_view model) {
  constexpr double kPi = std::numbers::pi;
  if (model == robot::kPuma560Akb) return Vector6::Zero();
  if (model == robot::kPuma560Rtb) return Vector6(0, kPi / 4, -kPi, 0, kPi / 4, 0);
  return absl::InvalidArgumentError(absl::StrCat("model: no default start for unknown '", model,
                                                 "'; expected puma560-akb or puma560-rtb"));
}

}  // namespace pumatune::path
