// utf8.h: UTF-8 checks of the text fields a scene or a request carries (protobuf string
// fields must hold valid UTF-8; the JSON writers reject anything else). Header-only: the
// core's validation, io/'s --set parsing and the service's request checks share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace magfilt {

// the offset of the first byte that does not start a well-formed UTF-8 sequence (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF); nullopt when s is valid.
inline std::optional<size_t> utf8_invalid_at(std::string_view s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;  // U+D800..U+DFFF are surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (size_t k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    i += len;
  }
  return std::nullopt;
}

// the number of code points of valid UTF-8 text (continuation bytes not counted).
inline size_t utf8_length(std::string_view s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

// "" for valid text, else "is not valid UTF-8 (byte 0xff at offset 3)" for a message.
inline std::string utf8_problem(std::string_view s) {
  const auto at = utf8_invalid_at(s);
  if (!at) return "";
  static const char* hex = "0123456789abcdef";
  const auto c = static_cast<unsigned char>(s[*at]);
  return std::string("is not valid UTF-8 (byte 0x") + hex[c >> 4] + hex[c & 15] + " at offset " +
         std::to_string(*at) + ")";
}

}  // namespace magfilt
