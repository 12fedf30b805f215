#include "client/output/json_output.h"

namespace pumatune::cli {

nlohmann::ordered_json VectorToJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

nlohmann::ordered_json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) rows.push_back(VectorToJson(M.row(i).transpose()));
  return rows;
}

}  // namespace pumatune::cli
