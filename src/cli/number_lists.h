#pragma once
// Comma-separated numbers on the command line: "X,Y,Z" for points, nine for a box's axes.

#include <Eigen/Core>
#include <span>
#include <string>

namespace pcan::cli {

// Exactly out.size() finite numbers separated by commas, nothing else; false otherwise.
[[nodiscard]] bool parseNumberList(const std::string& text, std::span<double> out);
[[nodiscard]] inline bool parsePoint(const std::string& text, Eigen::Vector3d& out) {
  return parseNumberList(text, {out.data(), 3});
}

}  // namespace pcan::cli
