#include "composite/placed_transport.hpp"

#include "util/error.hpp"

namespace vki::composite {

PlacedTransport::PlacedTransport(Transport& inner, std::vector<int> placement)
    : inner_(inner), placement_(std::move(placement)), logical_(placement_.size(), -1) {
  VKI_REQUIRE(placement_.size() == static_cast<size_t>(inner.size()), UsageError,
              "placement of " << placement_.size() << " ranks for " << inner.size());
  for (size_t l = 0; l < placement_.size(); ++l) {
    const int p = placement_[l];
    VKI_REQUIRE(p >= 0 && p < inner.size() && logical_[static_cast<size_t>(p)] == -1, UsageError,
                "placement is not a permutation of the ranks (rank " << p << " at " << l << ")");
    logical_[static_cast<size_t>(p)] = static_cast<int>(l);
  }
}

std::vector<std::string> PlacedTransport::all_gather(const std::string& value) {
  std::vector<std::string> by_inner = inner_.all_gather(value);
  std::vector<std::string> by_logical(by_inner.size());
  for (size_t l = 0; l < placement_.size(); ++l)
    by_logical[l] = std::move(by_inner[static_cast<size_t>(placement_[l])]);
  return by_logical;
}

}  // namespace vki::composite
