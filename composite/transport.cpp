#include "composite/transport.hpp"

#include <sstream>

#include "util/error.hpp"

namespace vki::composite {

void agree(Transport& transport, const std::string& step, const std::string& error_or_empty) {
  // A leading marker keeps "succeeded" apart from an empty error message.
  std::vector<std::string> all =
      transport.all_gather(error_or_empty.empty() ? "+" : "-" + error_or_empty);
  std::ostringstream failures;
  int failed = 0;
  for (size_t r = 0; r < all.size(); ++r) {
    if (all[r].front() == '+') continue;
    failures << (failed++ ? "; " : "") << "rank " << r << ": " << all[r].substr(1);
  }
  VKI_REQUIRE(
      failed == 0, CollectiveError,
      step << " failed on " << failed << " of " << all.size() << " ranks: " << failures.str());
}

void agree_same(Transport& transport, const std::string& what, const std::string& description) {
  std::vector<std::string> all = transport.all_gather(description);
  bool same = true;
  for (const auto& d : all) same = same && d == all.front();
  if (same) return;
  std::ostringstream ranks;
  for (size_t r = 0; r < all.size(); ++r)
    ranks << (r ? "; " : "") << "rank " << r << ": " << all[r];
  throw CollectiveError("ranks disagree on " + what + " (" + ranks.str() + ")");
}

}  // namespace vki::composite
