#include "spot_io/option_range.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace spot_io {
namespace {

TEST(OptionRange, InsideAndAtTheClosedEndsPasses) {
  EXPECT_EQ(CheckOptionRange({"--x", 0.0, 0.0, 1.0}), "");
  EXPECT_EQ(CheckOptionRange({"--x", 1.0, 0.0, 1.0}), "");
  EXPECT_EQ(CheckOptionRange({"--x", 0.5, 0.0, 1.0, "m", true}), "");
}

TEST(OptionRange, OutsideNanAndInfinityNameTheOptionRangeAndValue) {
  EXPECT_EQ(CheckOptionRange({"--payload-mass", 1e9, 0, 100, "kg"}),
            "--payload-mass must be in [0, 100] kg, got 1e+09");
  EXPECT_EQ(CheckOptionRange({"--rate", 0.0, 0, 1e4, "Hz", true}),
            "--rate must be in (0, 10000] Hz, got 0");
  EXPECT_EQ(CheckOptionRange({"--x", -0.1, 0, 1}), "--x must be in [0, 1], got -0.1");
  EXPECT_NE(CheckOptionRange({"--x", std::nan(""), 0, 1}), "");
  EXPECT_NE(CheckOptionRange({"--x", std::numeric_limits<double>::infinity(), 0, 1e308}), "");
  EXPECT_NE(CheckOptionRange({"--x", -std::numeric_limits<double>::infinity(), -1e308, 0}), "");
}

TEST(OptionRange, TheFirstProblemOfAListIsReported) {
  EXPECT_EQ(CheckOptionRanges({{"--a", 0.5, 0, 1}, {"--b", 2, 0, 1}, {"--c", 3, 0, 1}}),
            "--b must be in [0, 1], got 2");
  EXPECT_EQ(CheckOptionRanges({{"--a", 0.5, 0, 1}}), "");
}

}  // namespace
}  // namespace spot_io
