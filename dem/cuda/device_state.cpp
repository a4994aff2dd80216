#include "dem/cuda/device_state.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

namespace vki::dem {

DeviceState::DeviceState(const ParticleState& start, std::size_t capacity, cudaStream_t stream) {
  const std::size_t owned = start.local_count;
  capacity = std::max(capacity, owned);
  const auto upload = [&](auto& device, const auto& host, std::size_t stride) {
    using Value = typename std::decay_t<decltype(host)>::value_type;
    device = DeviceArray<Value>(capacity * stride);
    const std::size_t values = owned * stride;
    if (values > 0) {
      VKI_CUDA_CHECK(cudaMemcpyAsync(device.data(), host.data(), values * sizeof(Value),
                                     cudaMemcpyHostToDevice, stream));
    }
  };
  for (auto [device, host] : {std::pair{&x, &start.x},
                              {&y, &start.y},
                              {&z, &start.z},
                              {&vx, &start.vx},
                              {&vy, &start.vy},
                              {&vz, &start.vz},
                              {&wx, &start.wx},
                              {&wy, &start.wy},
                              {&wz, &start.wz},
                              {&radius, &start.radius}}) {
    upload(*device, *host, 1);
  }
  for (auto [device, host] : {std::pair{&spring_x, &start.spring_x},
                              {&spring_y, &start.spring_y},
                              {&spring_z, &start.spring_z}}) {
    upload(*device, *host, kMaxContacts);
  }
  upload(id, start.id, 1);
  upload(partner, start.contact_partner, kMaxContacts);
  for (auto* force : {&fx, &fy, &fz, &tx, &ty, &tz}) {
    *force = DeviceArray<double>(capacity);
    VKI_CUDA_CHECK(cudaMemsetAsync(force->data(), 0, force->bytes(), stream));
  }
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // the host vectors may go now
}

void DeviceState::reserve(std::size_t count, std::size_t owned, cudaStream_t stream) {
  if (count <= capacity()) return;
  const std::size_t room = count + count / 2;
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius}) a->grow(room, owned, stream);
  for (auto* a : {&fx, &fy, &fz, &tx, &ty, &tz}) a->grow(room, 0, stream);  // recomputed
  for (auto* a : {&spring_x, &spring_y, &spring_z}) {
    a->grow(room * kMaxContacts, owned * kMaxContacts, stream);
  }
  id.grow(room, owned, stream);
  partner.grow(room * kMaxContacts, owned * kMaxContacts, stream);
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
  std::size_t total = id.bytes() + partner.bytes();
  for (const auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius, &fx, &fy, &fz, &tx, &ty,
                        &tz, &spring_x, &spring_y, &spring_z})
    total += a->bytes();
  return total;
}

ParticleState DeviceState::download(std::size_t count, std::size_t owned,
                                    cudaStream_t stream) const {
  ParticleState s;
  for (auto [device, host] : {std::pair{&x, &s.x},
                              {&y, &s.y},
                              {&z, &s.z},
                              {&vx, &s.vx},
                              {&vy, &s.vy},
                              {&vz, &s.vz},
                              {&wx, &s.wx},
                              {&wy, &s.wy},
                              {&wz, &s.wz},
                              {&radius, &s.radius}}) {
    device->download(*host, count, stream);
  }
  for (auto [device, host] : {std::pair{&fx, &s.fx},
                              {&fy, &s.fy},
                              {&fz, &s.fz},
                              {&tx, &s.tx},
                              {&ty, &s.ty},
                              {&tz, &s.tz}}) {
    device->download(*host, owned, stream);
  }
  for (auto [device, host] :
       {std::pair{&spring_x, &s.spring_x}, {&spring_y, &s.spring_y}, {&spring_z, &s.spring_z}}) {
    device->download(*host, owned * kMaxContacts, stream);
  }
  id.download(s.id, count, stream);
  partner.download(s.contact_partner, owned * kMaxContacts, stream);
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));
  s.local_count = owned;
  return s;
}

}  // namespace vki::dem
