// Test helper for every parser test: the "file:line: reason" message a reader throws, or
// "no error" when it accepts the input (so an EXPECT on the message also fails on acceptance).
#pragma once

#include <string>

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats::testing {

template <typename Read>
std::string ParseErrorOf(Read&& read) {
  try {
    read();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace apmap::formats::testing
