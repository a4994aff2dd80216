// Errors of the in situ API: every failure carries the vki_status the C API returns, and steps
// that precede a collective operation are agreed on by every rank (DESIGN.md, "Errors are
// collective"): the rank that failed reports its own status, the others VKI_ERROR_COLLECTIVE,
// all with the same message naming the failing ranks.
#pragma once

#include <exception>
#include <string>

#include "composite/transport.hpp"
#include "util/error.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

class ApiError : public Error {
 public:
  ApiError(vki_status status, const std::string& message) : Error(message), status_(status) {}
  vki_status status() const { return status_; }

 private:
  vki_status status_;
};

// The status an exception stands for. `usage` is what a UsageError means in the step that threw
// it (bad argument, or an unwritable output), `system` what any other vki::Error means there.
vki_status status_of(const std::exception& error, vki_status usage = VKI_ERROR_INVALID_ARGUMENT,
                     vki_status system = VKI_ERROR_INTERNAL);

// Runs `step` and agrees on its outcome with every rank; throws ApiError on every rank if it
// failed on any.
template <class Step>
void agreed_step(composite::Transport& transport, const std::string& name, vki_status usage,
                 vki_status system, Step&& step) {
  vki_status mine = VKI_OK;
  std::string message;
  try {
    step();
  } catch (const std::exception& e) {
    mine = status_of(e, usage, system);
    message = e.what()[0] ? e.what() : "failed";
  }
  if (transport.size() == 1) {
    if (mine != VKI_OK) throw ApiError(mine, name + ": " + message);
    return;
  }
  try {
    composite::agree(transport, name, message);
  } catch (const composite::CollectiveError& e) {
    throw ApiError(mine == VKI_OK ? VKI_ERROR_COLLECTIVE : mine, e.what());
  }
}

}  // namespace vki::insitu
