// Tests of server/vision/image.h: checks, raw buffers and the PNG codec.
#include "server/vision/image.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace graspd::vision {
namespace {

Image Gradient(int channels) {
  Image image = MakeImage(7, 5, channels);
  for (std::size_t i = 0; i < image.data.size(); ++i)
    image.data[i] = static_cast<std::uint8_t>(i * 7);
  return image;
}

// PNG keeps every byte of a BGR and of a grey image.
TEST(ImageTest, PngRoundTripIsExact) {
  for (int channels : {1, 3}) {
    const Image image = Gradient(channels);
    const absl::StatusOr<std::string> png = EncodePng(image);
    ASSERT_TRUE(png.ok()) << png.status();
    const absl::StatusOr<Image> decoded = DecodeImage(*png);
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    EXPECT_EQ(decoded->width, 7);
    EXPECT_EQ(decoded->height, 5);
    EXPECT_EQ(decoded->channels, channels);
    EXPECT_EQ(decoded->data, image.data);
  }
}

// Bytes that are not an image are an error that names the field, not a crash.
TEST(ImageTest, UndecodableBytesAreAnError) {
  const absl::StatusOr<Image> garbage = DecodeImage("not an image at all", "frame 3 left");
  ASSERT_FALSE(garbage.ok());
  EXPECT_NE(garbage.status().message().find("frame 3 left"), std::string_view::npos);
  EXPECT_NE(garbage.status().message().find("neither PNG nor JPEG"), std::string_view::npos);
  EXPECT_FALSE(DecodeImage("").ok());
}

// A PNG cut short fails to decode with a message.
TEST(ImageTest, TruncatedPngIsAnError) {
  const std::string png = *EncodePng(Gradient(3));
  const absl::StatusOr<Image> cut = DecodeImage(std::string_view(png).substr(0, png.size() / 2));
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.status().message().find("decode"), std::string_view::npos);
}

// A raw buffer must hold exactly width * height * channels bytes.
TEST(ImageTest, WrapRawImageChecksTheSize) {
  const std::vector<std::uint8_t> bytes(640 * 480 * 3 - 1);
  const absl::StatusOr<Image> wrapped = WrapRawImage(640, 480, 3, bytes, "left");
  ASSERT_FALSE(wrapped.ok());
  EXPECT_NE(wrapped.status().message().find("921599 bytes"), std::string_view::npos);
  const std::vector<std::uint8_t> right(4 * 2);
  EXPECT_TRUE(WrapRawImage(4, 2, 1, right).ok());
  EXPECT_FALSE(WrapRawImage(4, 2, 2, right).ok());  // 2 channels are not accepted
}

// The area bound: a PNG header declaring 16384 x 16384 px (each side allowed) is refused before
// decoding, naming the pixel count; 16384 x 1024 passes the header check.
TEST(ImageTest, AreaAboveTheBoundIsRefusedFromTheHeader) {
  const absl::StatusOr<std::string> small = EncodePng(MakeImage(16384, 1024, 1));
  ASSERT_TRUE(small.ok());
  EXPECT_TRUE(DecodeImage(*small).ok());
  std::string huge = *small;
  // The IHDR height (bytes 20-23, big-endian) from 1024 to 16384: the header alone now declares
  // a 268 MP image (the data behind it is short, which decoding would find out).
  huge[20] = 0;
  huge[21] = 0;
  huge[22] = 0x40;
  huge[23] = 0;
  const absl::StatusOr<Image> refused = DecodeImage(huge, "frame 0 left");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("268435456 pixels, at most 16777216"),
            std::string::npos)
      << refused.status();
  EXPECT_THROW(MakeImage(16384, 16384, 1), std::invalid_argument);
}

// An image whose data does not match its sizes does not validate.
TEST(ImageTest, ValidateImageRejectsInconsistentSizes) {
  Image image = MakeImage(3, 3, 1);
  image.width = 4;
  EXPECT_FALSE(ValidateImage(image).ok());
  EXPECT_FALSE(ValidateImage(Image{}).ok());
}

}  // namespace
}  // namespace graspd::vision
