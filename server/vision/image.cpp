// graspd/server/vision/image.cpp: Image checks and the OpenCV codecs behind them.
#include "server/vision/image.h"

#include <algorithm>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/vision/detail/cv_image.h"

namespace graspd::vision {

namespace {

// Each side in [1, kMaxImageSide] and the area at most kMaxImagePixels, for a decoded image and
// for an encoded one's header alike.
absl::Status CheckImageSides(int width, int height, std::string_view field) {
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide) {
    return absl::InvalidArgumentError(Cat(field, " size ", width, "x", height,
                                          ": each side must be in [1, ", kMaxImageSide, "]"));
  }
  if (std::int64_t{width} * height > kMaxImagePixels) {
    return absl::InvalidArgumentError(Cat(field, " size ", width, "x", height, ": ",
                                          std::int64_t{width} * height, " pixels, at most ",
                                          kMaxImagePixels, " (4096 x 4096)"));
  }
  return absl::OkStatus();
}

}  // namespace

Image MakeImage(int width, int height, int channels, std::uint8_t fill) {
  const absl::Status size = CheckImageSides(width, height, "MakeImage");
  GRASPD_CHECK_ARG(size.ok(), std::string(size.message()));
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
  if (absl::Status s = CheckImageSides(image.width, image.height, field); !s.ok()) return s;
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

namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

std::span<const std::uint8_t> AsBytes(std::string_view bytes) {
  return {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
}

bool IsPng(std::span<const std::uint8_t> b) {
  return b.size() >= 8 && std::equal(b.begin(), b.begin() + 8, std::begin(kPngSignature));
}
bool IsJpeg(std::span<const std::uint8_t> b) {
  return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

std::uint32_t BigEndian32(std::span<const std::uint8_t> b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}
std::uint16_t BigEndian16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}

// PNG: the signature, then the IHDR chunk (length 13, "IHDR", width and height big-endian).
absl::StatusOr<EncodedImageSize> PngSize(std::span<const std::uint8_t> b, std::string_view field) {
  constexpr std::size_t kIhdrEnd = 8 + 4 + 4 + 13;
  if (b.size() < kIhdrEnd || BigEndian32(b, 8) != 13 || b[12] != 'I' || b[13] != 'H' ||
      b[14] != 'D' || b[15] != 'R') {
    return absl::InvalidArgumentError(
        Cat(field, ": cannot decode the PNG header: no IHDR chunk after the signature"));
  }
  return EncodedImageSize{BigEndian32(b, 16), BigEndian32(b, 20)};
}

// The JPEG markers that start a frame header (SOF0-SOF15 but DHT, JPG and DAC).
bool IsStartOfFrame(std::uint8_t marker) {
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

// JPEG: the segments after SOI up to the first SOF, whose payload is precision (1 byte),
// height and width (2 bytes each, big-endian).
absl::StatusOr<EncodedImageSize> JpegSize(std::span<const std::uint8_t> b, std::string_view field) {
  std::size_t at = 2;  // after SOI
  while (at + 1 < b.size()) {
    if (b[at] != 0xFF) {
      return absl::InvalidArgumentError(
          Cat(field, ": cannot decode the JPEG header: no marker at byte ", at));
    }
    const std::uint8_t marker = b[at + 1];
    at += 2;
    if (marker == 0xFF) {  // fill byte before a marker
      --at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no payload
    if (marker == 0xD9 || marker == 0xDA) break;  // end of image or a scan: no frame header
    if (at + 2 > b.size()) break;
    const std::size_t length = BigEndian16(b, at);  // counts its own two bytes
    if (length < 2) {
      return absl::InvalidArgumentError(
          Cat(field, ": cannot decode the JPEG header: a segment of length ", length));
    }
    if (IsStartOfFrame(marker)) {
      if (length < 7 || at + 7 > b.size()) break;
      return EncodedImageSize{BigEndian16(b, at + 5), BigEndian16(b, at + 3)};
    }
    at += length;
  }
  return absl::InvalidArgumentError(
      Cat(field, ": cannot decode the JPEG header: no frame header (SOF) before the data ends"));
}

}  // namespace

absl::StatusOr<EncodedImageSize> ReadEncodedImageSize(std::string_view bytes,
                                                      std::string_view field) {
  const std::span<const std::uint8_t> b = AsBytes(bytes);
  if (IsPng(b)) return PngSize(b, field);
  if (IsJpeg(b)) return JpegSize(b, field);
  return absl::InvalidArgumentError(
      Cat(field, ": ", bytes.size(), " bytes are neither PNG nor JPEG (bad magic number)"));
}

absl::StatusOr<Image> DecodeImage(std::string_view bytes, std::string_view field) {
  if (bytes.empty()) return absl::InvalidArgumentError(Cat(field, ": no bytes to decode"));
  // The header first: OpenCV would try every codec it knows, and allocate whatever size the
  // header declares before it finds the data missing.
  const absl::StatusOr<EncodedImageSize> size = ReadEncodedImageSize(bytes, field);
  if (!size.ok()) return size.status();
  if (absl::Status s = CheckImageSides(size->width, size->height, field); !s.ok()) return s;
  const bool png = IsPng(AsBytes(bytes));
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
