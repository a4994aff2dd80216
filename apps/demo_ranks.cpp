// The single-rank DemoRanks; demo_ranks_mpi.cpp has the MPI one.
#include "apps/demo_ranks.hpp"

#include "util/error.hpp"

namespace vki::apps {
namespace {

class SingleRank final : public DemoRanks {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  unsigned per_node() const override { return 1; }
  dem::Domain& domain() override { return domain_; }
  vkinsitu::Context open(const vki_config& config) override { return vkinsitu::Context(config); }
  bool all(bool value) override { return value; }
  void max(std::vector<double>&) override {}
  void agree(const std::string& step, const std::string& error, const std::string&) override {
    VKI_REQUIRE(error.empty(), UsageError, step << ": " << error);
  }
  [[noreturn]] void stop_all(const std::string& error) override { throw Error(error); }

 private:
  dem::SingleRankDomain domain_;
};

}  // namespace

std::unique_ptr<DemoRanks> single_rank() { return std::make_unique<SingleRank>(); }

#ifndef VKINSITU_HAVE_MPI
std::unique_ptr<DemoRanks> mpi_ranks(bool) { return nullptr; }
#endif

}  // namespace vki::apps
