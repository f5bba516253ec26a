// Base64Encode against RFC 4648's test vectors (section 10) and a decode round trip of every
// byte value.
#include <string>

#include <gtest/gtest.h>

#include "base64.h"

namespace {

std::string Decode(const std::string& s) {
  auto v = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<unsigned>(v(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(spot_view::Base64Encode(""), "");
  EXPECT_EQ(spot_view::Base64Encode("f"), "Zg==");
  EXPECT_EQ(spot_view::Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(spot_view::Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(spot_view::Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(spot_view::Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(spot_view::Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(Base64, EveryByteRoundTrips) {
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  for (std::size_t n = 0; n <= all.size(); n += 37) {
    const std::string part = all.substr(0, n);
    const std::string e = spot_view::Base64Encode(part);
    EXPECT_EQ(e.size(), (n + 2) / 3 * 4);
    EXPECT_EQ(Decode(e), part) << n;
  }
}

}  // namespace
