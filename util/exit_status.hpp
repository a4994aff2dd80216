// The one mapping from errors to exit statuses that every program of the project uses:
// UsageError (bad input) → 2 with "PROGRAM: error: ...", any other exception → 1 with
// "PROGRAM: failed: ...", otherwise whatever the body returns. A bad flag that CLI11 finds
// before the body runs exits 2 too (util/command_line.hpp).
#pragma once

#include <cstdio>
#include <exception>

#include "util/error.hpp"

namespace vki {

template <class Body>
int run_reporting_errors(const char* program, Body&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace vki
