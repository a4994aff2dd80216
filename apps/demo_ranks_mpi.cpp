// DemoRanks over MPI_COMM_WORLD (built with VKINSITU_MPI).
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "apps/demo_ranks.hpp"
#include "composite/mpi_transport.hpp"
#include "dem/mpi_domain.hpp"
#include "util/error.hpp"
#include "vkinsitu/vkinsitu_mpi.hpp"

namespace vki::apps {
namespace {

// MPI_Init_thread and MPI_Finalize, around everything else the ranks own.
class MpiRuntime {
 public:
  explicit MpiRuntime(int required) {
    VKI_REQUIRE(MPI_Init_thread(nullptr, nullptr, required, &provided_) == MPI_SUCCESS, Error,
                "MPI_Init_thread failed");
  }
  ~MpiRuntime() { MPI_Finalize(); }
  MpiRuntime(const MpiRuntime&) = delete;
  MpiRuntime& operator=(const MpiRuntime&) = delete;
  int provided() const { return provided_; }

 private:
  int provided_ = MPI_THREAD_SINGLE;
};

class MpiRanks final : public DemoRanks {
 public:
  explicit MpiRanks(bool threads) : runtime_(threads ? MPI_THREAD_MULTIPLE : MPI_THREAD_FUNNELED) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // The same on every rank: the library's answer to the same request.
    VKI_REQUIRE(!threads || runtime_.provided() >= MPI_THREAD_MULTIPLE, UsageError,
                "--async under MPI needs MPI_THREAD_MULTIPLE, but this MPI provides only level "
                    << runtime_.provided() << "; run without --async");
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    int node_size = 1;
    MPI_Comm_size(node, &node_size);
    MPI_Comm_free(&node);
    per_node_ = static_cast<unsigned>(node_size);
    domain_.emplace(MPI_COMM_WORLD);
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  unsigned per_node() const override { return per_node_; }
  dem::Domain& domain() override { return *domain_; }
  vkinsitu::Context open(const vki_config& config) override {
    return vkinsitu::initialize_mpi(config, MPI_COMM_WORLD);
  }
  bool all(bool value) override {
    int mine = value ? 1 : 0, every = 0;
    MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return every == 1;
  }
  void agree(const std::string& step, const std::string& error,
             const std::string& description) override {
    composite::agree(*transport_, step, error);
    if (!description.empty()) composite::agree_same(*transport_, step, description);
  }
  [[noreturn]] void stop_all(const std::string& error) override {
    std::fprintf(stderr, "vkinsitu: failed: rank %d of %d: %s; stopping every rank\n", rank_, size_,
                 error.c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    std::abort();  // MPI_Abort does not return
  }
  void max(std::vector<double>& values) override {
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX,
                  MPI_COMM_WORLD);
  }

 private:
  MpiRuntime runtime_;  // first in, last out
  // For agree(): its own duplicate of MPI_COMM_WORLD.
  std::unique_ptr<composite::Transport> transport_ = composite::make_mpi_transport();
  int rank_ = 0, size_ = 1;
  unsigned per_node_ = 1;
  std::optional<dem::MpiDomain> domain_;
};

}  // namespace

std::unique_ptr<DemoRanks> mpi_ranks(bool threads) { return std::make_unique<MpiRanks>(threads); }

}  // namespace vki::apps
