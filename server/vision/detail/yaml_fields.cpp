// graspd/server/vision/detail/yaml_fields.cpp
#include "server/vision/detail/yaml_fields.h"

#include <cmath>

#include "server/common/strings.h"

namespace graspd::vision::detail {

absl::StatusOr<cv::FileStorage> OpenYamlText(std::string_view text, std::string_view source) {
  if (text.find("%YAML") != 0) {
    return absl::InvalidArgumentError(
        Cat(source, ": must start with the OpenCV FileStorage header %YAML:1.0"));
  }
  try {
    cv::FileStorage fs(std::string(text), cv::FileStorage::READ | cv::FileStorage::MEMORY |
                                              cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return absl::InvalidArgumentError(Cat(source, ": not FileStorage YAML"));
    return fs;
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(Cat(source, ": not FileStorage YAML: ", e.err));
  }
}

bool HasKey(const cv::FileStorage& fs, const std::string& key) {
  return !fs[key].empty();
}

absl::StatusOr<int> ReadInt(const cv::FileStorage& fs, const std::string& key,
                            std::string_view source) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return absl::InvalidArgumentError(Cat(source, ": missing key ", key));
  if (!node.isInt()) {
    return absl::InvalidArgumentError(Cat(source, " ", key, ": expected an integer"));
  }
  return static_cast<int>(node);
}

absl::StatusOr<double> ReadReal(const cv::FileStorage& fs, const std::string& key,
                                std::string_view source) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return absl::InvalidArgumentError(Cat(source, ": missing key ", key));
  if (!node.isReal() && !node.isInt()) {
    return absl::InvalidArgumentError(Cat(source, " ", key, ": expected a number"));
  }
  const double value = static_cast<double>(node);
  if (!std::isfinite(value)) {
    return absl::InvalidArgumentError(Cat(source, " ", key, " = ", value, ": must be finite"));
  }
  return value;
}

absl::StatusOr<std::string> ReadString(const cv::FileStorage& fs, const std::string& key,
                                       std::string_view source) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return absl::InvalidArgumentError(Cat(source, ": missing key ", key));
  if (!node.isString()) {
    return absl::InvalidArgumentError(Cat(source, " ", key, ": expected a string"));
  }
  return static_cast<std::string>(node);
}

absl::StatusOr<Eigen::MatrixXd> ReadMatrix(const cv::FileStorage& fs, const std::string& key,
                                           int rows, int cols, std::string_view source) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return absl::InvalidArgumentError(Cat(source, ": missing key ", key));
  cv::Mat mat;
  try {
    node >> mat;
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(
        Cat(source, " ", key, ": expected an opencv-matrix: ", e.err));
  }
  if (mat.empty() || mat.channels() != 1) {
    return absl::InvalidArgumentError(
        Cat(source, " ", key, ": expected a ", rows, "x", cols, " opencv-matrix"));
  }
  if (mat.rows != rows || mat.cols != cols) {
    return absl::InvalidArgumentError(Cat(source, " ", key, ": expected a ", rows, "x", cols,
                                          " matrix, got ", mat.rows, "x", mat.cols));
  }
  cv::Mat as_double;
  mat.convertTo(as_double, CV_64F);
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double value = as_double.at<double>(r, c);
      if (!std::isfinite(value)) {
        return absl::InvalidArgumentError(
            Cat(source, " ", key, "(", r, ",", c, ") = ", value, ": must be finite"));
      }
      out(r, c) = value;
    }
  }
  return out;
}

cv::Mat ToCvMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c)
      out.at<double>(r, c) = m(r, c);
  }
  return out;
}

}  // namespace graspd::vision::detail
