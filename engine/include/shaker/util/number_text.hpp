#pragma once
// Numbers in messages: the shortest text that reads back as the same double, so that a
// refusal names the exact value it saw.
#include <charconv>
#include <string>

namespace shaker {

inline std::string shortest_text(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

}  // namespace shaker
