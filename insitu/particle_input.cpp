#include "insitu/particle_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "insitu/api_error.hpp"
#include "util/parallel.hpp"

namespace vki::insitu {
namespace {

// VKI_MEMORY_HOST or, in a CUDA build, VKI_MEMORY_CUDA; `what` names the argument.
void check_memory(int memory, const std::string& what) {
#ifndef VKINSITU_HAVE_CUDA
  if (memory == VKI_MEMORY_CUDA)
    throw ApiError(VKI_ERROR_UNSUPPORTED,
                   what +
                       " VKI_MEMORY_CUDA: this build of vkinsitu has no CUDA support "
                       "(configured with VKINSITU_CUDA=OFF); use VKI_MEMORY_HOST");
#endif
  if (memory != VKI_MEMORY_HOST && memory != VKI_MEMORY_CUDA)
    throw ApiError(
        VKI_ERROR_INVALID_ARGUMENT,
        what + ": expected VKI_MEMORY_HOST or VKI_MEMORY_CUDA, got " + std::to_string(memory));
}

size_t element_size(int type) { return type == VKI_FLOAT32 ? sizeof(float) : sizeof(double); }

void fail(const std::string& message) { throw ApiError(VKI_ERROR_INVALID_ARGUMENT, message); }

bool present(const vki_array& a) { return a.data != nullptr || raw_enum(a.type) != VKI_TYPE_NONE; }

// `elements`: how many values one particle's entry holds (3 for xyz).
void check_array(const char* name, const vki_array& a, uint64_t count, size_t elements) {
  const int type = raw_enum(a.type);
  if (type != VKI_FLOAT32 && type != VKI_FLOAT64)
    fail(std::string("particles.") + name + ".type: expected VKI_FLOAT32 or VKI_FLOAT64, got " +
         std::to_string(type));
  if (count == 0) return;
  if (a.data == nullptr) fail(std::string("particles.") + name + ".data is NULL");
  const size_t entry = elements * element_size(type);
  if (a.stride != 0 && a.stride < entry)
    fail(std::string("particles.") + name + ".stride " + std::to_string(a.stride) +
         " is smaller than one entry (" + std::to_string(entry) + " bytes; 0 means packed)");
  const size_t stride = a.stride ? a.stride : entry;
  if ((count - 1) > (std::numeric_limits<uint64_t>::max() - entry) / stride)
    fail(std::string("particles.") + name + ": count x stride overflows the address space");
}

// Reads component `component` of `elements` per entry of particles [first, end) into
// store(i, value).
template <class T, class Store>
void read_component(const vki_array& a, size_t offset, size_t packed, uint64_t first, uint64_t end,
                    const Store& store) {
  const size_t stride = a.stride ? a.stride : packed;
  const std::byte* p = static_cast<const std::byte*>(a.data) + offset + first * stride;
  for (uint64_t i = first; i < end; ++i, p += stride) {
    T value;
    std::memcpy(&value, p, sizeof value);
    store(i, static_cast<double>(value));
  }
}

template <class Store>
void read_into(const vki_array& a, size_t component, size_t elements, uint64_t first, uint64_t end,
               const Store& store) {
  const size_t size = element_size(raw_enum(a.type));
  if (raw_enum(a.type) == VKI_FLOAT32)
    read_component<float>(a, component * size, elements * size, first, end, store);
  else
    read_component<double>(a, component * size, elements * size, first, end, store);
}

}  // namespace

void check_arrays(const vki_particle_arrays& p) {
  check_memory(raw_enum(p.memory), "particles.memory");
  if (p.count > std::numeric_limits<uint32_t>::max())
    fail("particles.count " + std::to_string(p.count) + " exceeds 2^32 - 1 particles a rank");
  const bool soa = present(p.x) || present(p.y) || present(p.z);
  if (soa && present(p.xyz)) fail("particles: give x, y, z or xyz, not both");
  if (soa) {
    check_array("x", p.x, p.count, 1);
    check_array("y", p.y, p.count, 1);
    check_array("z", p.z, p.count, 1);
  } else if (present(p.xyz) || p.count > 0) {
    check_array("xyz", p.xyz, p.count, 3);
  }
  if (present(p.radius))
    check_array("radius", p.radius, p.count, 1);
  else if (p.count > 0 && !(std::isfinite(p.constant_radius) && p.constant_radius > 0))
    fail("particles: radius.data is NULL and constant_radius (" +
         std::to_string(p.constant_radius) + ") is not a positive finite number");
  if (present(p.scalar)) check_array("scalar", p.scalar, p.count, 1);
}

void read_particles(const vki_particle_arrays& p, Particles& out) {
  const uint64_t n = p.count;
  out.spheres.resize(n);
  out.global_index.clear();
  out.source = "the attached particles";
  if (n == 0) {
    out.scalar.clear();
    return;
  }
  out.input_was_float32 = raw_enum((present(p.xyz) ? p.xyz : p.x).type) == VKI_FLOAT32;
  const bool aos = present(p.xyz), radii = present(p.radius), scalars = present(p.scalar);
  out.scalar.resize(scalars ? n : 0);
  const auto field = [&](double Sphere::*f) {
    return [&out, f](uint64_t i, double v) { out.spheres[i].*f = v; };
  };
  // On every core, in blocks whose spheres stay in cache while their four fields are written:
  // one pass over the spheres' memory, not four.
  constexpr uint64_t kBlock = 4096;
  parallel_for(n, [&](uint64_t begin, uint64_t end) {
    for (uint64_t first = begin; first < end; first += kBlock) {
      const uint64_t last = std::min(end, first + kBlock);
      read_into(aos ? p.xyz : p.x, 0, aos ? 3 : 1, first, last, field(&Sphere::x));
      read_into(aos ? p.xyz : p.y, aos ? 1 : 0, aos ? 3 : 1, first, last, field(&Sphere::y));
      read_into(aos ? p.xyz : p.z, aos ? 2 : 0, aos ? 3 : 1, first, last, field(&Sphere::z));
      if (radii)
        read_into(p.radius, 0, 1, first, last, field(&Sphere::radius));
      else
        for (uint64_t i = first; i < last; ++i) out.spheres[i].radius = p.constant_radius;
      if (scalars)
        read_into(p.scalar, 0, 1, first, last, [&](uint64_t i, double v) { out.scalar[i] = v; });
    }
  });
}

void check_allocation(uint64_t count, int type, int layout, int memory) {
  check_memory(memory, "vki_allocate_particles: memory");
  if (type != VKI_FLOAT32 && type != VKI_FLOAT64)
    fail("vki_allocate_particles: type must be VKI_FLOAT32 or VKI_FLOAT64, got " +
         std::to_string(type));
  if (layout != VKI_LAYOUT_SOA && layout != VKI_LAYOUT_AOS)
    fail("vki_allocate_particles: layout must be VKI_LAYOUT_SOA or VKI_LAYOUT_AOS, got " +
         std::to_string(layout));
  if (count == 0) fail("vki_allocate_particles: count must be at least 1");
  if (count > std::numeric_limits<uint32_t>::max())
    fail("vki_allocate_particles: count " + std::to_string(count) + " exceeds 2^32 - 1");
}

ParticleBuffers::ParticleBuffers(uint64_t count, int type, int layout, int memory,
                                 bool with_scalar) {
  check_allocation(count, type, layout, memory);
  VKI_REQUIRE(memory == VKI_MEMORY_HOST, Error, "ParticleBuffers hold host memory only");
  const size_t components = with_scalar ? 5 : 4, size = element_size(type);
  storage_.resize((count * components * size + sizeof(double) - 1) / sizeof(double));
  std::byte* base = reinterpret_cast<std::byte*>(storage_.data());
  // AoS: component c of particle i at base + (i * components + c) * size.
  // SoA: component c's array starts at base + c * count * size.
  const size_t step = layout == VKI_LAYOUT_AOS ? size : count * size;
  pointers_.stride = layout == VKI_LAYOUT_AOS ? components * size : size;
  void** slots[] = {&pointers_.x, &pointers_.y, &pointers_.z, &pointers_.radius, &pointers_.scalar};
  vki_array* arrays[] = {&arrays_.x, &arrays_.y, &arrays_.z, &arrays_.radius, &arrays_.scalar};
  for (size_t c = 0; c < components; ++c) {
    *slots[c] = base + c * step;
    *arrays[c] = {base + c * step, static_cast<vki_type>(type), pointers_.stride};
  }
  arrays_.count = count;
  arrays_.memory = VKI_MEMORY_HOST;
}

}  // namespace vki::insitu
