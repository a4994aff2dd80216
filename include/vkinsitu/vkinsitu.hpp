// vkinsitu C++ API: a header-only RAII wrapper over the C API (vkinsitu.h). Every failing call
// throws vkinsitu::Error carrying the vki_status and vki_last_error()'s message; the Context
// destructor finalizes (collectively, under MPI) and never throws. For MPI include
// vkinsitu_mpi.hpp.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "vkinsitu/vkinsitu.h"

namespace vkinsitu {

class Error : public std::runtime_error {
 public:
  Error(vki_status status, const std::string& message)
      : std::runtime_error(std::string(vki_status_name(status)) + ": " + message),
        status_(status) {}
  vki_status status() const { return status_; }

 private:
  vki_status status_;
};

inline void check(vki_status status) {
  if (status != VKI_OK) throw Error(status, vki_last_error());
}

struct Config : vki_config {
  Config() : vki_config(vki_config_default()) {}
  static Config load(const std::string& path) {
    Config config;
    check(vki_config_load(path.c_str(), &config));
    return config;
  }
};

class Context {
 public:
  explicit Context(const vki_config& config) { check(vki_initialize(&config, &handle_)); }
  // Takes ownership of a handle from vki_initialize or vki_initialize_mpi.
  explicit Context(vki_context* handle) : handle_(handle) {}
  ~Context() {
    if (handle_) vki_finalize(handle_);
  }
  Context(Context&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  Context& operator=(Context&& other) noexcept {
    if (this != &other) {
      if (handle_) vki_finalize(handle_);
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  void attach(const vki_particle_arrays& arrays) { check(vki_attach_particles(handle_, &arrays)); }
  vki_particle_buffers allocate(uint64_t count, vki_type type, vki_layout layout,
                                vki_memory memory = VKI_MEMORY_HOST, bool with_scalar = false) {
    vki_particle_buffers buffers{};
    check(vki_allocate_particles(handle_, count, type, layout, memory, with_scalar ? 1 : 0,
                                 &buffers));
    return buffers;
  }
  void set_particle_count(uint64_t count) { check(vki_set_particle_count(handle_, count)); }
  vki_frame_stats visualize(int64_t step) {
    vki_frame_stats stats{};
    check(vki_visualize(handle_, step, &stats));
    return stats;
  }
  // Finalizes now, reporting failure (the destructor cannot).
  void finalize() { check(vki_finalize(std::exchange(handle_, nullptr))); }

  vki_context* handle() const { return handle_; }

 private:
  vki_context* handle_ = nullptr;
};

}  // namespace vkinsitu
