// What the C entry points share (c_api.cpp, c_api_mpi.cpp): turning exceptions into a status and
// the thread's last-error message, and starting a session over a transport.
#pragma once

#include <memory>

#include "composite/transport.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

// Records `message` as this thread's last error and returns `status`.
vki_status fail_call(vki_status status, const char* message);

// Runs `call`; any exception becomes its status and the last error, success clears it.
template <class Call>
vki_status guarded(Call&& call) noexcept;

// vki_initialize over `transport` (collective over its ranks).
vki_status initialize_session(std::shared_ptr<composite::Transport> transport,
                              const vki_config* config, vki_context** context) noexcept;

}  // namespace vki::insitu

#include "insitu/api_error.hpp"

template <class Call>
vki_status vki::insitu::guarded(Call&& call) noexcept {
  try {
    call();
    return fail_call(VKI_OK, "");
  } catch (const std::exception& e) {
    return fail_call(status_of(e), e.what());
  } catch (...) {
    return fail_call(VKI_ERROR_INTERNAL, "unknown failure");
  }
}
