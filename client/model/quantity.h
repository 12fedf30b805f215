// A computed quantity of the robot model with its name, unit and labels, printable as JSON or as
// a text table.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"

namespace pumatune::cli {

struct Quantity {
  std::string key;        // JSON key and table title, named as in the equations: "tau", "M", "g"
  std::string title;      // what it is, with its unit, e.g. "gravity torque g(q), N·m"
  Eigen::MatrixXd value;  // one column for a vector
  std::vector<std::string> column_labels;  // of a vector's elements, or a matrix's columns
  std::vector<std::string> row_labels;     // of a matrix's rows
};

// The labels "1".."6" of the joints.
std::vector<std::string> JointLabels();

// A vector as an array of numbers, a matrix as an array of rows.
nlohmann::ordered_json QuantityToJson(const Quantity& quantity);

// The title, then a table: a vector as one row under its element labels, a matrix as rows.
std::string FormatQuantity(const Quantity& quantity);

}  // namespace pumatune::cli
