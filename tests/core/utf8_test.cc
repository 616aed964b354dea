// utf8_test.cc: the UTF-8 check of scene and request text (core/utf8.h) against RFC 3629's
// well-formed sequences.
#include "core/utf8.h"

#include <gtest/gtest.h>

namespace magfilt {
namespace {

TEST(Utf8, AcceptsWellFormedText) {
  EXPECT_FALSE(utf8_invalid_at(""));
  EXPECT_FALSE(utf8_invalid_at("plain ascii"));
  EXPECT_FALSE(utf8_invalid_at("caf\xc3\xa9"));                // U+00E9
  EXPECT_FALSE(utf8_invalid_at("\xe2\x82\xac"));               // U+20AC
  EXPECT_FALSE(utf8_invalid_at("\xed\x9f\xbf"));               // U+D7FF, below surrogates
  EXPECT_FALSE(utf8_invalid_at("\xf0\x9f\x98\x80"));           // U+1F600
  EXPECT_FALSE(utf8_invalid_at("\xf4\x8f\xbf\xbf"));           // U+10FFFF, the last
  EXPECT_FALSE(utf8_invalid_at(std::string_view("a\0b", 3)));  // NUL is a character
}

TEST(Utf8, FindsTheFirstBadByte) {
  EXPECT_EQ(utf8_invalid_at("caf\xff"), 3u);
  EXPECT_EQ(utf8_invalid_at("\x80"), 0u);                  // a lone continuation byte
  EXPECT_EQ(utf8_invalid_at("ab\xc0\x80"), 2u);            // overlong NUL
  EXPECT_EQ(utf8_invalid_at("\xe0\x80\xaf"), 0u);          // overlong '/'
  EXPECT_EQ(utf8_invalid_at("\xed\xa0\x80"), 0u);          // U+D800, a surrogate
  EXPECT_EQ(utf8_invalid_at("\xf4\x90\x80\x80"), 0u);      // above U+10FFFF
  EXPECT_EQ(utf8_invalid_at("x\xe2\x82"), 1u);             // cut short at the end
  EXPECT_EQ(utf8_invalid_at("\xc3\xa9\xe2\x28\xa1"), 2u);  // bad second continuation
}

TEST(Utf8, LengthCountsCharactersAndTheMessageNamesTheByte) {
  EXPECT_EQ(utf8_length("caf\xc3\xa9"), 4u);
  EXPECT_EQ(utf8_length("\xf0\x9f\x98\x80!"), 2u);
  EXPECT_EQ(utf8_problem("ok"), "");
  EXPECT_EQ(utf8_problem("caf\xff"), "is not valid UTF-8 (byte 0xff at offset 3)");
}

}  // namespace
}  // namespace magfilt
