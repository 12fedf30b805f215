#include "client/model/quantity.h"

#include "client/output/json_output.h"
#include "client/output/text_table.h"

namespace pumatune::cli {

std::vector<std::string> JointLabels() { return {"1", "2", "3", "4", "5", "6"}; }

nlohmann::ordered_json QuantityToJson(const Quantity& quantity) {
  return quantity.value.cols() == 1 ? VectorToJson(quantity.value.col(0))
                                    : MatrixToJson(quantity.value);
}

std::string FormatQuantity(const Quantity& quantity) {
  const bool vector = quantity.value.cols() == 1;
  std::vector<std::string> header = {vector ? "" : quantity.key};
  header.insert(header.end(), quantity.column_labels.begin(), quantity.column_labels.end());
  TextTable table(header);
  auto add_row = [&table](const std::string& label, const Eigen::VectorXd& values) {
    std::vector<std::string> cells = {label};
    for (double x : values) cells.push_back(FormatNumber(x));
    table.AddRow(cells);
  };
  if (vector) {
    add_row(quantity.key, quantity.value.col(0));
  } else {
    for (Eigen::Index i = 0; i < quantity.value.rows(); ++i) {
      add_row(quantity.row_labels[i], quantity.value.row(i).transpose());
    }
  }
  return quantity.title + "\n" + table.Format();
}

}  // namespace pumatune::cli
