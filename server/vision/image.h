// graspd/server/vision/image.h: an 8-bit image as a plain value, and its PNG/JPEG codecs.
//
// What. Image is what crosses the boundary of server/vision: the service, the Servo RPC and
// the controllers see this struct, never OpenCV (which stays inside server/vision's .cpp).
// Layout: row-major, channels interleaved, no row padding, so
//   data.size() == width * height * channels and pixel (x, y) channel c is
//   data[(y * width + x) * channels + c].
// channels is 1 (grey or a mask) or 3 (BGR, OpenCV's order). Pixel (0, 0) is the top-left
// pixel; integer pixel coordinates are pixel centres (formats/stereo-stream.md).
// Masks (segmentation.h) are 1-channel Images: 0 background, 255 object, grey levels in
// between are the fraction of the pixel the object covers (anti-aliased edges, sub-pixel).
//
// Errors: every function that reads outside input returns absl::Status naming the field,
// the value and the rule; nothing here throws.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace graspd::vision {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;                // 1 (grey, mask) or 3 (BGR)
  std::vector<std::uint8_t> data;  // width * height * channels bytes, row-major, interleaved

  bool empty() const { return data.empty(); }
  std::size_t index(int x, int y, int c = 0) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
            static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(channels) +
           static_cast<std::size_t>(c);
  }
  std::uint8_t at(int x, int y, int c = 0) const { return data[index(x, y, c)]; }
  std::uint8_t& at(int x, int y, int c = 0) { return data[index(x, y, c)]; }
};

// Largest side, and largest area, accepted from outside input (pixels): they keep a hostile
// header or calibration from allocating. 16384 px admits wide strips; 4096 x 4096 px (16.8 MP,
// 50 MB as BGR) is above any stereo camera a grasping rig uses, where 16384 x 16384 px would be
// 805 MB per image, two per frame.
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{4096} * 4096;

// A width x height image with every byte set to `fill`.
// @throws std::invalid_argument if a size is outside [1, kMaxImageSide], the area above
// kMaxImagePixels, or channels not 1 or 3.
Image MakeImage(int width, int height, int channels, std::uint8_t fill = 0);

// OK iff sizes are in [1, kMaxImageSide], the area at most kMaxImagePixels, channels is 1 or 3
// and data.size() matches.
// `field` names the image in the message (e.g. "frame 3 left").
absl::Status ValidateImage(const Image& image, std::string_view field = "image");

// Copies a raw interleaved buffer after checking that it holds exactly
// width * height * channels bytes.
absl::StatusOr<Image> WrapRawImage(int width, int height, int channels,
                                   std::span<const std::uint8_t> bytes,
                                   std::string_view field = "image");

// The size a PNG (its IHDR chunk) or a JPEG (its first SOF frame header) declares, read
// without decoding: a few bytes can declare an image of gigabytes, so callers compare this
// with what they expect before DecodeImage allocates anything. InvalidArgument naming `field`
// if the bytes are not a PNG/JPEG or the header is cut short or malformed.
struct EncodedImageSize {
  std::int64_t width = 0;
  std::int64_t height = 0;
};
absl::StatusOr<EncodedImageSize> ReadEncodedImageSize(std::string_view bytes,
                                                      std::string_view field = "image");

// PNG or JPEG bytes (8-bit grey, BGR or BGRA; alpha is dropped) to an Image.
// InvalidArgument if the bytes are empty, not a PNG/JPEG, declare a side above kMaxImageSide or
// an area above kMaxImagePixels (checked on the header, before any pixel memory is allocated),
// or are undecodable.
absl::StatusOr<Image> DecodeImage(std::string_view bytes, std::string_view field = "image");

// Lossless PNG bytes of a valid image.
absl::StatusOr<std::string> EncodePng(const Image& image);

// Files: the format comes from the extension on writing (.png recommended, lossless).
absl::StatusOr<Image> ReadImageFile(const std::filesystem::path& path);
absl::Status WriteImageFile(const std::filesystem::path& path, const Image& image);

// A 1-channel copy: BGR to grey by OpenCV's weights (0.114 B + 0.587 G + 0.299 R).
Image ToGrey(const Image& image);

}  // namespace graspd::vision
