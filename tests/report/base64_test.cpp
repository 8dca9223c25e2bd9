#include "flip/report/base64.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace flip::report {
namespace {

TEST(Base64Test, EncodesTheRfc4648Vectors) {
  EXPECT_EQ(encodeBase64(""), "");
  EXPECT_EQ(encodeBase64("f"), "Zg==");
  EXPECT_EQ(encodeBase64("fo"), "Zm8=");
  EXPECT_EQ(encodeBase64("foo"), "Zm9v");
  EXPECT_EQ(encodeBase64("foob"), "Zm9vYg==");
  EXPECT_EQ(encodeBase64("foobar"), "Zm9vYmFy");
}

TEST(Base64Test, DecodesWhatItEncodesAndRefusesBadText) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  for (std::size_t n : {0u, 1u, 2u, 3u, 255u, 256u}) {
    const auto back = decodeBase64(encodeBase64(bytes.substr(0, n)));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, bytes.substr(0, n));
  }
  EXPECT_FALSE(decodeBase64("Zm9").has_value());
  EXPECT_FALSE(decodeBase64("Zm9*").has_value());
}

TEST(Base64Test, Float32ArraysAreTheirLittleEndianBytes) {
  const std::vector<float> values = {1.0f, -2.5f};
  const auto bytes = decodeBase64(encodeFloat32(values));
  ASSERT_TRUE(bytes.has_value());
  ASSERT_EQ(bytes->size(), 8u);
  float back[2];
  std::memcpy(back, bytes->data(), 8);
  EXPECT_EQ(back[0], 1.0f);
  EXPECT_EQ(back[1], -2.5f);
  EXPECT_EQ(encodeUint8({1, 2, 4}), "AQIE");
}

}  // namespace
}  // namespace flip::report
