// The single-rank DemoRanks; demo_ranks_mpi.cpp has the MPI one.
#include "apps/demo_ranks.hpp"

#include <sstream>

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
  std::vector<std::string> all_gather(const std::string& value) override { return {value}; }

 private:
  dem::SingleRankDomain domain_;
};

}  // namespace

std::unique_ptr<DemoRanks> single_rank() { return std::make_unique<SingleRank>(); }

void agree(DemoRanks& ranks, const std::string& step, const std::string& error,
           const std::string& description) {
  if (ranks.size() == 1) {
    VKI_REQUIRE(error.empty(), UsageError, step << ": " << error);
    return;
  }
  // One gather carries both: "!" + error, or "=" + description.
  const std::vector<std::string> all =
      ranks.all_gather(error.empty() ? "=" + description : "!" + error);
  std::ostringstream failed, described;
  bool same = true;
  for (size_t r = 0; r < all.size(); ++r) {
    if (all[r][0] == '!') failed << "\n  rank " << r << ": " << all[r].substr(1);
    described << "\n  rank " << r << ": " << all[r].substr(1);
    same = same && all[r] == all[0];
  }
  VKI_REQUIRE(failed.str().empty(), UsageError, step << ":" << failed.str());
  VKI_REQUIRE(same, UsageError, "the ranks disagree on " << step << ":" << described.str());
}

#ifndef VKINSITU_HAVE_MPI
std::unique_ptr<DemoRanks> mpi_ranks(bool) { return nullptr; }
#endif

}  // namespace vki::apps
