#pragma once
// Short, printable excerpts of user input for error messages: a message never echoes a whole
// value (one fuzzed file held a 523,116-character string) nor bytes that are not UTF-8.
#include <cstddef>
#include <string>
#include <string_view>

namespace brachiate::detail {

// Length of the valid UTF-8 sequence starting at text[i] (1-4), or 0 if the byte there does not
// start one (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF).
inline std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

// At most `max_chars` characters of `text`, control characters and bytes that are not UTF-8
// written as \xNN, and "... (N bytes)" when cut.
inline std::string excerpt(std::string_view text, std::size_t max_chars = 40) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  std::size_t i = 0, chars = 0;
  while (i < text.size() && chars < max_chars) {
    const std::size_t n = utf8_sequence(text, i);
    const auto c = static_cast<unsigned char>(text[i]);
    if (n == 0 || c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
    ++chars;
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace brachiate::detail
