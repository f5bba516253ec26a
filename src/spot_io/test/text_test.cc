#include "spot_io/text.h"
#include "spot_io/split_list.h"

#include <gtest/gtest.h>

namespace spot_io {
namespace {

TEST(Text, EscapeXml) {
  EXPECT_EQ(EscapeXml("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&apos;x&apos;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(EscapeXml("stone_1"), "stone_1");
  EXPECT_EQ(EscapeXml("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac");  // UTF-8 kept
  EXPECT_EQ(EscapeXml(std::string("a\0b\x1b\x7f", 5)), "a?b??");
  EXPECT_EQ(EscapeXml("\xff\xc3"), "??");            // not UTF-8
  EXPECT_EQ(EscapeXml("\xed\xa0\x80"), "???");       // a surrogate
  EXPECT_EQ(EscapeXml("\xc0\xaf"), "??");            // overlong
  EXPECT_EQ(EscapeXml("\t\n"), "\t\n");
}

TEST(Text, SplitList) {
  using V = std::vector<std::string>;
  EXPECT_EQ(SplitList("a,b,,c"), (V{"a", "b", "c"}));
  EXPECT_EQ(SplitList(""), V{});
  EXPECT_EQ(SplitList(",,"), V{});
  EXPECT_EQ(SplitList(",x,"), V{"x"});
  EXPECT_EQ(SplitList("field"), V{"field"});
  EXPECT_EQ(SplitList("1..3;7", ';'), (V{"1..3", "7"}));
}

TEST(Text, Printable) {
  EXPECT_EQ(Printable("abc"), "abc");
  EXPECT_EQ(Printable("a\nb\x1b[31m"), "a\\x0Ab\\x1B[31m");
  EXPECT_EQ(Printable(std::string(100, 'n'), 10), std::string(10, 'n') + "... (100 bytes)");
  EXPECT_EQ(Printable("\xc3\xa9\xc3\xa9", 3), "\xc3\xa9\xc3\xa9");  // whole characters
}

}  // namespace
}  // namespace spot_io
