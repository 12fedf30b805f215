// Eigen vectors and matrices as JSON: a vector is an array of numbers, a matrix an array of rows.
// nlohmann prints doubles with round-trip precision; non-finite values print as null.
#pragma once

#include <Eigen/Core>

#include "nlohmann/json.hpp"

namespace pumatune::cli {

nlohmann::ordered_json VectorToJson(const Eigen::Ref<const Eigen::VectorXd>& v);
nlohmann::ordered_json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& M);

}  // namespace pumatune::cli
