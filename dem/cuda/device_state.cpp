#include "dem/cuda/device_state.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

namespace vki::dem {
namespace {

// Which particles an array holds values of: every particle (owned and ghosts), the owned ones
// (forces), or the owned ones' kMaxContacts contact slots (spring history).
enum class Span { kAll, kOwned, kHistory };

template <typename T>
struct Field {
  DeviceArray<T> DeviceState::*device;
  std::vector<T> ParticleState::*host;
  Span span;
};

constexpr Field<double> kDoubleFields[] = {
    {&DeviceState::x, &ParticleState::x, Span::kAll},
    {&DeviceState::y, &ParticleState::y, Span::kAll},
    {&DeviceState::z, &ParticleState::z, Span::kAll},
    {&DeviceState::vx, &ParticleState::vx, Span::kAll},
    {&DeviceState::vy, &ParticleState::vy, Span::kAll},
    {&DeviceState::vz, &ParticleState::vz, Span::kAll},
    {&DeviceState::wx, &ParticleState::wx, Span::kAll},
    {&DeviceState::wy, &ParticleState::wy, Span::kAll},
    {&DeviceState::wz, &ParticleState::wz, Span::kAll},
    {&DeviceState::radius, &ParticleState::radius, Span::kAll},
    {&DeviceState::fx, &ParticleState::fx, Span::kOwned},
    {&DeviceState::fy, &ParticleState::fy, Span::kOwned},
    {&DeviceState::fz, &ParticleState::fz, Span::kOwned},
    {&DeviceState::tx, &ParticleState::tx, Span::kOwned},
    {&DeviceState::ty, &ParticleState::ty, Span::kOwned},
    {&DeviceState::tz, &ParticleState::tz, Span::kOwned},
    {&DeviceState::spring_x, &ParticleState::spring_x, Span::kHistory},
    {&DeviceState::spring_y, &ParticleState::spring_y, Span::kHistory},
    {&DeviceState::spring_z, &ParticleState::spring_z, Span::kHistory},
};
constexpr Field<uint32_t> kIdFields[] = {
    {&DeviceState::id, &ParticleState::id, Span::kAll},
    {&DeviceState::partner, &ParticleState::contact_partner, Span::kHistory},
};

// Every array of the state, as visit(field).
template <typename Visit>
void for_each_field(Visit&& visit) {
  for (const auto& field : kDoubleFields) visit(field);
  for (const auto& field : kIdFields) visit(field);
}

// Values an array of `span` holds for `count` particles of which `owned` are owned.
std::size_t values_of(Span span, std::size_t count, std::size_t owned) {
  return span == Span::kAll ? count : span == Span::kOwned ? owned : owned * kMaxContacts;
}

}  // namespace

DeviceState::DeviceState(const ParticleState& start, std::size_t capacity, cudaStream_t stream) {
  const std::size_t owned = start.local_count;
  capacity = std::max(capacity, owned);
  for_each_field([&](const auto& field) {
    auto& device = this->*field.device;
    const auto& host = start.*field.host;
    device = std::decay_t<decltype(device)>(values_of(field.span, capacity, capacity));
    if (field.span == Span::kOwned) {  // the forces of a step not yet computed
      if (device.bytes() > 0)
        VKI_CUDA_CHECK(cudaMemsetAsync(device.data(), 0, device.bytes(), stream));
    } else if (const std::size_t values = values_of(field.span, owned, owned); values > 0) {
      VKI_CUDA_CHECK(cudaMemcpyAsync(device.data(), host.data(), values * sizeof(host[0]),
                                     cudaMemcpyHostToDevice, stream));
    }
  });
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // the host vectors may go now
}

void DeviceState::reserve(std::size_t count, std::size_t owned, cudaStream_t stream) {
  if (count <= capacity()) return;
  const std::size_t room = count + count / 2;
  for_each_field([&](const auto& field) {
    // Forces are recomputed by the next step: nothing of them is kept.
    const std::size_t keep = field.span == Span::kOwned ? 0 : values_of(field.span, owned, owned);
    (this->*field.device).grow(values_of(field.span, room, room), keep, stream);
  });
}

ParticleArrays DeviceState::arrays() const {
  return {x.data(),       y.data(),  z.data(),       vx.data(),       vy.data(),
          vz.data(),      wx.data(), wy.data(),      wz.data(),       radius.data(),
          id.data(),      fx.data(), fy.data(),      fz.data(),       tx.data(),
          ty.data(),      tz.data(), partner.data(), spring_x.data(), spring_y.data(),
          spring_z.data()};
}

kernels::MutableParticles DeviceState::mutable_particles() const {
  return {arrays(), radius.data(), id.data()};
}

std::size_t DeviceState::bytes() const {
  std::size_t total = 0;
  for_each_field([&](const auto& field) { total += (this->*field.device).bytes(); });
  return total;
}

ParticleState DeviceState::download(std::size_t count, std::size_t owned,
                                    cudaStream_t stream) const {
  ParticleState s;
  for_each_field([&](const auto& field) {
    (this->*field.device).download(s.*field.host, values_of(field.span, count, owned), stream);
  });
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));
  s.local_count = owned;
  return s;
}

}  // namespace vki::dem
