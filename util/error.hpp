// Typed errors used across vkinsitu. A UsageError is the user's fault (bad file, bad flag, bad
// argument) and maps to exit status 2 in the command line; any other Error is a failure of the
// system (device lost, out of memory) and maps to exit status 1. Checks are always on: nothing here
// compiles away in release builds.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vki {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input of any kind: the message names the file, flag or argument and the problem.
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace vki

// Throws ErrorType with a message streamed from the remaining arguments when cond is false:
//   VKI_REQUIRE(n > 0, UsageError, "--size: width must be positive, got " << n);
#define VKI_REQUIRE(cond, ErrorType, ...)  \
  do {                                     \
    if (!(cond)) {                         \
      std::ostringstream vki_message_;     \
      vki_message_ << __VA_ARGS__;         \
      throw ErrorType(vki_message_.str()); \
    }                                      \
  } while (0)
