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

// An image whose data does not match its sizes does not validate.
TEST(ImageTest, ValidateImageRejectsInconsistentSizes) {
  Image image = MakeImage(3, 3, 1);
  image.width = 4;
  EXPECT_FALSE(ValidateImage(image).ok());
  EXPECT_FALSE(ValidateImage(Image{}).ok());
}

}  // namespace
}  // namespace graspd::vision
