// The C entry points of vkinsitu.h. Each one validates its arguments, finds the session, and
// turns every exception into a status: nothing here throws or aborts.
#include <chrono>
#include <optional>
#include <string>

#include "composite/local_transport.hpp"
#include "insitu/c_api_support.hpp"
#include "insitu/config_file.hpp"
#include "insitu/registry.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {
namespace {

thread_local std::string last_error;

// One virtual rank: the sort-last path with a transport that never waits.
struct SingleRank {
  composite::LocalFabric fabric{1};
  composite::LocalTransport transport{fabric, 0};
};

// A collective call's session: the handle's, or, when the handle is bad but a session is live,
// the live one with the problem to report to every rank (so no other rank is left waiting).
struct Target {
  Session& session;
  std::optional<ApiError> problem;
};
Target collective_target(vki_context* handle, const char* call) {
  Registry& registry = Registry::instance();
  try {
    return {registry.find(handle), std::nullopt};
  } catch (const ApiError& e) {
    ApiError problem(e.status(), std::string(call) + ": " + e.what());
    if (!registry.live()) throw problem;
    return {*registry.live(), problem};
  }
}

Session& local_target(vki_context* handle, const char* call) {
  try {
    return Registry::instance().find(handle);
  } catch (const ApiError& e) {
    throw ApiError(e.status(), std::string(call) + ": " + e.what());
  }
}

}  // namespace

vki_status fail_call(vki_status status, const char* message) {
  try {
    last_error = message;
  } catch (...) {
    last_error.clear();  // out of memory for the message itself: the status still tells
  }
  return status;
}

vki_status initialize_session(std::shared_ptr<composite::Transport> transport,
                              const vki_config* config, vki_context** context) noexcept {
  return guarded([&] {
    Registry& registry = Registry::instance();
    std::lock_guard lock(registry.mutex());
    if (context) *context = nullptr;
    std::optional<ApiError> problem;
    if (!config)
      problem.emplace(VKI_ERROR_INVALID_ARGUMENT, "config is NULL");
    else if (!context)
      problem.emplace(VKI_ERROR_INVALID_ARGUMENT, "context (the output) is NULL");
    else if (registry.live())
      problem.emplace(VKI_ERROR_INVALID_STATE,
                      "a context is already live in this process; vki_finalize it first");
    auto session =
        std::make_unique<Session>(std::move(transport), config, problem ? &*problem : nullptr);
    *context = registry.add(std::move(session));
  });
}

}  // namespace vki::insitu

using namespace vki::insitu;

extern "C" {

vki_config vki_config_default(void) { return default_config(); }

vki_status vki_config_load(const char* path, vki_config* config) {
  return guarded([&] {
    if (!path) throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "vki_config_load: path is NULL");
    if (!config) throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "vki_config_load: config is NULL");
    *config = load_config_file(path);
  });
}

vki_status vki_initialize(const vki_config* config, vki_context** context) {
  std::shared_ptr<SingleRank> rank;
  try {
    rank = std::make_shared<SingleRank>();
  } catch (const std::exception& e) {
    return fail_call(VKI_ERROR_OUT_OF_MEMORY, e.what());
  }
  return initialize_session(std::shared_ptr<vki::composite::Transport>(rank, &rank->transport),
                            config, context);
}

vki_status vki_attach_particles(vki_context* context, const vki_particle_arrays* arrays) {
  return guarded([&] {
    std::lock_guard lock(Registry::instance().mutex());
    Session& session = local_target(context, "vki_attach_particles");
    try {
      session.attach(arrays);
    } catch (const ApiError& e) {
      throw ApiError(e.status(), std::string("vki_attach_particles: ") + e.what());
    }
  });
}

vki_status vki_allocate_particles(vki_context* context, uint64_t count, vki_type type,
                                  vki_layout layout, vki_memory memory, int with_scalar,
                                  vki_particle_buffers* buffers) {
  return guarded([&] {
    std::lock_guard lock(Registry::instance().mutex());
    if (buffers) *buffers = {};
    Session& session = local_target(context, "vki_allocate_particles");
    if (!buffers)
      throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "vki_allocate_particles: buffers is NULL");
    *buffers = session.allocate(count, raw_enum(type), raw_enum(layout), raw_enum(memory),
                                with_scalar != 0);
  });
}

vki_status vki_set_particle_count(vki_context* context, uint64_t count) {
  return guarded([&] {
    std::lock_guard lock(Registry::instance().mutex());
    local_target(context, "vki_set_particle_count").set_particle_count(count);
  });
}

vki_status vki_visualize(vki_context* context, int64_t step, vki_frame_stats* stats) {
  const auto start = std::chrono::steady_clock::now();
  return guarded([&] {
    std::lock_guard lock(Registry::instance().mutex());
    if (stats) *stats = {};
    Target target = collective_target(context, "vki_visualize");
    vki_frame_stats mine{};
    target.session.visualize(step, target.problem ? &*target.problem : nullptr, mine);
    mine.total_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (stats) *stats = mine;
  });
}

vki_status vki_finalize(vki_context* context) {
  return guarded([&] {
    Registry& registry = Registry::instance();
    std::lock_guard lock(registry.mutex());
    Target target = collective_target(context, "vki_finalize");
    target.session.agree_finalize(target.problem ? &*target.problem : nullptr);
    const std::optional<ApiError> write_error = target.session.finish_writes();
    registry.remove();
    if (write_error) throw *write_error;
  });
}

const char* vki_last_error(void) { return last_error.c_str(); }

const char* vki_status_name(vki_status status) {
  switch (status) {
    case VKI_OK:
      return "VKI_OK";
    case VKI_ERROR_INVALID_ARGUMENT:
      return "VKI_ERROR_INVALID_ARGUMENT";
    case VKI_ERROR_INVALID_STATE:
      return "VKI_ERROR_INVALID_STATE";
    case VKI_ERROR_UNSUPPORTED:
      return "VKI_ERROR_UNSUPPORTED";
    case VKI_ERROR_OUT_OF_MEMORY:
      return "VKI_ERROR_OUT_OF_MEMORY";
    case VKI_ERROR_IO:
      return "VKI_ERROR_IO";
    case VKI_ERROR_DEVICE:
      return "VKI_ERROR_DEVICE";
    case VKI_ERROR_COLLECTIVE:
      return "VKI_ERROR_COLLECTIVE";
    case VKI_ERROR_INTERNAL:
      return "VKI_ERROR_INTERNAL";
  }
  return "unknown status";
}

}  // extern "C"
