// cuda-ipc's one-node rule, without a GPU: ranks of one process agree they share a host, and
// ranks whose hosts differ get the same refusal naming the hosts.
#include <gtest/gtest.h>

#include <mutex>
#include <set>

#include "composite/local_transport.hpp"
#include "cuda_interop/cuda_ipc_transport.hpp"

namespace vki::cuda {
namespace {

// A transport whose collective reports the hosts it was given (no point-to-point messages).
class HostsTransport : public composite::Transport {
 public:
  explicit HostsTransport(std::vector<std::string> hosts) : hosts_(std::move(hosts)) {}
  int rank() const override { return 0; }
  int size() const override { return static_cast<int>(hosts_.size()); }
  const char* name() const override { return "hosts"; }
  composite::Request send(int, int, std::span<const std::byte>) override { return 0; }
  composite::Request receive(int, int, std::span<std::byte>) override { return 0; }
  composite::Completion wait_any(std::span<composite::Request>) override { return {}; }
  std::vector<std::string> all_gather(const std::string&) override { return hosts_; }

 private:
  std::vector<std::string> hosts_;
};

TEST(CudaIpcNodes, RanksOfOneProcessShareTheirHost) {
  std::mutex mutex;
  std::set<std::string> answers;
  composite::run_local_ranks(3, [&](composite::Transport& t) {
    const std::string answer = ranks_on_several_nodes(t);
    std::lock_guard lock(mutex);
    answers.insert(answer);
  });
  EXPECT_EQ(answers, std::set<std::string>{""});
}

TEST(CudaIpcNodes, RanksOnTwoHostsAreNamed) {
  HostsTransport t({"node-a", "node-a", "node-b"});
  const std::string answer = ranks_on_several_nodes(t);
  EXPECT_NE(answer.find("node-a"), std::string::npos) << answer;
  EXPECT_NE(answer.find("node-b"), std::string::npos) << answer;
  EXPECT_NE(answer.find("one node"), std::string::npos) << answer;
}

}  // namespace
}  // namespace vki::cuda
