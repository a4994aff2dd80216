// The handles of the C API. A vki_context* is a number, never a pointer the caller could leave
// dangling: numbers are not reused, so a finalized or made-up handle is told apart from the
// live one without touching freed memory. At most one session is live per process.
#pragma once

#include <memory>
#include <mutex>

#include "insitu/session.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

class Registry {
 public:
  static Registry& instance();

  // The live session, or null.
  Session* live() const { return live_.get(); }
  // The live session if `handle` names it; otherwise throws ApiError saying what is wrong.
  Session& find(vki_context* handle) const;
  vki_context* add(std::unique_ptr<Session> session);
  void remove();  // destroys the live session

  std::mutex& mutex() { return mutex_; }

 private:
  std::mutex mutex_;  // one call at a time: sessions are not thread-safe
  uintptr_t next_ = 1, live_id_ = 0;
  std::unique_ptr<Session> live_;
};

}  // namespace vki::insitu
