#include "insitu/registry.hpp"

namespace vki::insitu {

Registry& Registry::instance() {
  static Registry registry;
  return registry;
}

Session& Registry::find(vki_context* handle) const {
  const auto id = reinterpret_cast<uintptr_t>(handle);
  if (handle == nullptr) throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "context is NULL");
  if (live_ && id == live_id_) return *live_;
  if (id < next_)
    throw ApiError(VKI_ERROR_INVALID_STATE, "the context was finalized (use after vki_finalize)");
  throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "not a context vki_initialize returned");
}

vki_context* Registry::add(std::unique_ptr<Session> session) {
  live_ = std::move(session);
  live_id_ = next_++;
  return reinterpret_cast<vki_context*>(live_id_);
}

void Registry::remove() {
  live_.reset();
  live_id_ = 0;
}

}  // namespace vki::insitu
