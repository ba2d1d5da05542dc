// graspd/server/vision/detail/yaml_fields.h: reading typed fields out of an OpenCV
// FileStorage with messages that name the key, what was found and what was expected.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace graspd::vision::detail {

// The FileStorage of YAML text in memory; InvalidArgument naming `source` if OpenCV rejects it.
absl::StatusOr<cv::FileStorage> OpenYamlText(std::string_view text, std::string_view source);

absl::StatusOr<int> ReadInt(const cv::FileStorage& fs, const std::string& key,
                            std::string_view source);
absl::StatusOr<double> ReadReal(const cv::FileStorage& fs, const std::string& key,
                                std::string_view source);
absl::StatusOr<std::string> ReadString(const cv::FileStorage& fs, const std::string& key,
                                       std::string_view source);
// A rows x cols matrix (any numeric depth), every entry finite.
absl::StatusOr<Eigen::MatrixXd> ReadMatrix(const cv::FileStorage& fs, const std::string& key,
                                           int rows, int cols, std::string_view source);
bool HasKey(const cv::FileStorage& fs, const std::string& key);

cv::Mat ToCvMat(const Eigen::MatrixXd& m);

}  // namespace graspd::vision::detail
