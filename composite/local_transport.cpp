#include "composite/local_transport.hpp"

#include <cstring>
#include <exception>
#include <thread>

#include "util/error.hpp"

namespace vki::composite {

Request LocalTransport::send(int peer, int tag, std::span<const std::byte> bytes) {
  VKI_REQUIRE(peer >= 0 && peer < size(), Error, "local transport: no rank " << peer);
  {
    std::lock_guard lock(fabric_.mutex_);
    fabric_.mailbox_[{rank_, peer, tag}].emplace_back(bytes.begin(), bytes.end());
  }
  fabric_.changed_.notify_all();
  pending_.push_back({true, peer, tag, {}});
  return static_cast<Request>(pending_.size() - 1);
}

Request LocalTransport::receive(int peer, int tag, std::span<std::byte> bytes) {
  VKI_REQUIRE(peer >= 0 && peer < size(), Error, "local transport: no rank " << peer);
  pending_.push_back({false, peer, tag, bytes});
  return static_cast<Request>(pending_.size() - 1);
}

Completion LocalTransport::wait_any(std::span<Request> requests) {
  std::unique_lock lock(fabric_.mutex_);
  for (;;) {
    bool any_pending = false;
    for (size_t i = 0; i < requests.size(); ++i) {
      if (requests[i] == kNoRequest) continue;
      any_pending = true;
      Pending& p = pending_.at(static_cast<size_t>(requests[i]));
      if (p.is_send) {
        requests[i] = kNoRequest;
        return {i, 0};
      }
      auto box = fabric_.mailbox_.find({p.peer, rank_, p.tag});
      if (box == fabric_.mailbox_.end() || box->second.empty()) continue;
      std::vector<std::byte> message = std::move(box->second.front());
      box->second.erase(box->second.begin());
      VKI_REQUIRE(message.size() <= p.bytes.size(), Error,
                  "local transport: a message of " << message.size() << " bytes from rank "
                                                   << p.peer << " overflows a receive of "
                                                   << p.bytes.size());
      if (!message.empty()) std::memcpy(p.bytes.data(), message.data(), message.size());
      requests[i] = kNoRequest;
      return {i, message.size()};
    }
    VKI_REQUIRE(any_pending, Error, "local transport: wait_any with nothing pending");
    VKI_REQUIRE(!fabric_.aborted_, Error, "local transport: another rank failed");
    fabric_.changed_.wait(lock);
  }
}

std::vector<std::string> LocalTransport::all_gather(const std::string& value) {
  std::unique_lock lock(fabric_.mutex_);
  // Wait until the previous gather has been read by everyone.
  fabric_.changed_.wait(lock, [&] { return fabric_.departed_ == 0 || fabric_.aborted_; });
  VKI_REQUIRE(!fabric_.aborted_, Error, "local transport: another rank failed");
  if (fabric_.arrived_ == 0) fabric_.gathered_.assign(size(), {});
  fabric_.gathered_[rank_] = value;
  ++fabric_.arrived_;
  fabric_.changed_.notify_all();
  fabric_.changed_.wait(lock, [&] { return fabric_.arrived_ == size() || fabric_.aborted_; });
  VKI_REQUIRE(!fabric_.aborted_, Error, "local transport: another rank failed");
  std::vector<std::string> result = fabric_.gathered_;
  if (++fabric_.departed_ == size()) {
    fabric_.arrived_ = 0;
    fabric_.departed_ = 0;
    fabric_.changed_.notify_all();
  }
  return result;
}

void run_local_ranks(int ranks, const std::function<void(Transport&)>& body) {
  LocalFabric fabric(ranks);
  std::vector<std::exception_ptr> errors(ranks);
  int first_failure = -1;  // the root cause; later failures are mostly "another rank failed"
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      LocalTransport transport(fabric, r);
      try {
        body(transport);
      } catch (...) {
        errors[r] = std::current_exception();
        std::lock_guard lock(fabric.mutex_);
        if (!fabric.aborted_) first_failure = r;
        fabric.aborted_ = true;
        fabric.changed_.notify_all();
      }
    });
  }
  for (auto& t : threads) t.join();
  if (first_failure >= 0) std::rethrow_exception(errors[first_failure]);
}

}  // namespace vki::composite
