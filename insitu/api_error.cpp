#include "insitu/api_error.hpp"

#include <new>

namespace vki::insitu {

vki_status status_of(const std::exception& error, vki_status usage, vki_status system) {
  if (auto* api = dynamic_cast<const ApiError*>(&error)) return api->status();
  if (dynamic_cast<const composite::CollectiveError*>(&error)) return VKI_ERROR_COLLECTIVE;
  if (dynamic_cast<const std::bad_alloc*>(&error)) return VKI_ERROR_OUT_OF_MEMORY;
  if (dynamic_cast<const UsageError*>(&error)) return usage;
  if (dynamic_cast<const Error*>(&error)) return system;
  return VKI_ERROR_INTERNAL;
}

}  // namespace vki::insitu
