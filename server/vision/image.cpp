// graspd/server/vision/image.cpp: Image checks and the OpenCV codecs behind them.
#include "server/vision/image.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/vision/detail/cv_image.h"

namespace graspd::vision {

Image MakeImage(int width, int height, int channels, std::uint8_t fill) {
  GRASPD_CHECK_ARG(
      width >= 1 && width <= kMaxImageSide && height >= 1 && height <= kMaxImageSide,
      Cat("MakeImage size ", width, "x", height, ": must be in [1, ", kMaxImageSide, "]"));
  GRASPD_CHECK_ARG(channels == 1 || channels == 3,
                   Cat("MakeImage channels = ", channels, ": must be 1 or 3"));
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.data.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                        static_cast<std::size_t>(channels),
                    fill);
  return image;
}

absl::Status ValidateImage(const Image& image, std::string_view field) {
  if (image.width < 1 || image.width > kMaxImageSide || image.height < 1 ||
      image.height > kMaxImageSide) {
    return absl::InvalidArgumentError(Cat(field, " size ", image.width, "x", image.height,
                                          ": each side must be in [1, ", kMaxImageSide, "]"));
  }
  if (image.channels != 1 && image.channels != 3) {
    return absl::InvalidArgumentError(
        Cat(field, " channels = ", image.channels, ": must be 1 (grey) or 3 (BGR)"));
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) *
                               static_cast<std::size_t>(image.height) *
                               static_cast<std::size_t>(image.channels);
  if (image.data.size() != expected) {
    return absl::InvalidArgumentError(Cat(field, " data holds ", image.data.size(),
                                          " bytes: must be width*height*channels = ", expected));
  }
  return absl::OkStatus();
}

absl::StatusOr<Image> WrapRawImage(int width, int height, int channels,
                                   std::span<const std::uint8_t> bytes, std::string_view field) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.data.assign(bytes.begin(), bytes.end());
  if (absl::Status status = ValidateImage(image, field); !status.ok()) return status;
  return image;
}

absl::StatusOr<Image> DecodeImage(std::string_view bytes, std::string_view field) {
  if (bytes.empty()) return absl::InvalidArgumentError(Cat(field, ": no bytes to decode"));
  // Check the magic numbers first: OpenCV would try every codec it knows.
  const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool png =
      bytes.size() >= 8 && raw[0] == 0x89 && raw[1] == 'P' && raw[2] == 'N' && raw[3] == 'G';
  const bool jpeg = bytes.size() >= 3 && raw[0] == 0xFF && raw[1] == 0xD8 && raw[2] == 0xFF;
  if (!png && !jpeg) {
    return absl::InvalidArgumentError(
        Cat(field, ": ", bytes.size(), " bytes are neither PNG nor JPEG (bad magic number)"));
  }
  cv::Mat decoded;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(Cat(field, ": cannot decode: ", e.what()));
  }
  if (decoded.empty()) {
    return absl::InvalidArgumentError(
        Cat(field, ": cannot decode the ", png ? "PNG" : "JPEG", " bytes (truncated or corrupt)"));
  }
  if (decoded.depth() != CV_8U) {
    return absl::InvalidArgumentError(Cat(field, ": only 8-bit images are accepted"));
  }
  if (decoded.channels() == 4) {
    cv::cvtColor(decoded, decoded, cv::COLOR_BGRA2BGR);
  } else if (decoded.channels() == 2) {
    return absl::InvalidArgumentError(Cat(field, ": grey+alpha images are not accepted"));
  }
  if (decoded.cols > kMaxImageSide || decoded.rows > kMaxImageSide) {
    return absl::InvalidArgumentError(Cat(field, " size ", decoded.cols, "x", decoded.rows,
                                          ": each side must be at most ", kMaxImageSide));
  }
  return detail::FromMat(decoded);
}

absl::StatusOr<std::string> EncodePng(const Image& image) {
  if (absl::Status status = ValidateImage(image); !status.ok()) return status;
  std::vector<unsigned char> buffer;
  if (!cv::imencode(".png", detail::AsMat(image), buffer)) {
    return absl::InternalError("EncodePng: OpenCV could not encode the image");
  }
  return std::string(buffer.begin(), buffer.end());
}

absl::StatusOr<Image> ReadImageFile(const std::filesystem::path& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) return absl::NotFoundError(Cat(path.string(), ": cannot read: ", error.message()));
  std::string bytes(size, '\0');
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return absl::NotFoundError(Cat(path.string(), ": cannot open"));
  const std::size_t read = std::fread(bytes.data(), 1, bytes.size(), file);
  std::fclose(file);
  if (read != bytes.size()) return absl::DataLossError(Cat(path.string(), ": short read"));
  return DecodeImage(bytes, path.string());
}

absl::Status WriteImageFile(const std::filesystem::path& path, const Image& image) {
  if (absl::Status status = ValidateImage(image, path.string()); !status.ok()) return status;
  bool written = false;
  try {
    written = cv::imwrite(path.string(), detail::AsMat(image));
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(Cat(path.string(), ": cannot write: ", e.what()));
  }
  if (!written) return absl::InvalidArgumentError(Cat(path.string(), ": cannot write"));
  return absl::OkStatus();
}

Image ToGrey(const Image& image) {
  if (image.channels == 1) return image;
  cv::Mat grey;
  cv::cvtColor(detail::AsMat(image), grey, cv::COLOR_BGR2GRAY);
  return detail::FromMat(grey);
}

}  // namespace graspd::vision
