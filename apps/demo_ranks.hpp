// The ranks a demo runs on: this process alone, or every rank of MPI_COMM_WORLD under an MPI
// launcher. The demo owns MPI (it is the simulation): it initializes MPI with the thread level
// --async needs and hands the in situ API and the DEM their communicators. The few collective
// operations the run needs beyond the DEM's and the API's own are here, so the demo's loop reads
// the same on one rank and on many.
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem/domain.hpp"
#include "vkinsitu/vkinsitu.hpp"

namespace vki::apps {

class DemoRanks {
 public:
  virtual ~DemoRanks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual unsigned per_node() const = 0;  // ranks sharing this node's cores
  virtual dem::Domain& domain() = 0;
  // Collective: the in situ context over these ranks.
  virtual vkinsitu::Context open(const vki_config& config) = 0;
  // Collective: true on every rank when `value` is true on every rank.
  virtual bool all(bool value) = 0;
  // Collective: each element replaced by its maximum over the ranks.
  virtual void max(std::vector<double>& values) = 0;
  // Collective: every rank passes its own error in `step` (empty if none) and, unless
  // `description` is empty, what it is about to do. Throws UsageError on every rank, naming
  // each rank's error or listing the descriptions, unless no rank failed and all describe the
  // same (composite::agree and agree_same): so a rank whose flags are bad, that means another
  // run (MPMD launches) or whose DEM could not be set up fails them all, instead of leaving the
  // others waiting in the DEM's exchanges.
  virtual void agree(const std::string& step, const std::string& error,
                     const std::string& description) = 0;
  // Ends every rank at once after printing `error` as this rank's (MPI_Abort, exit status 1):
  // for failures of work the ranks do not agree on, such as a DEM step. On one rank, throws it.
  [[noreturn]] virtual void stop_all(const std::string& error) = 0;
};

// Runs `step`: on several ranks an exception becomes the returned message (never empty), for
// agree() to fail every rank with; on one it propagates as it is.
template <class Step>
std::string attempt(DemoRanks& ranks, Step&& step) {
  if (ranks.size() == 1) {
    step();
    return {};
  }
  try {
    step();
  } catch (const std::exception& e) {
    return *e.what() ? e.what() : "an error without a message";
  }
  return {};
}

// Runs `step`, work the ranks do not agree on (agreeing on every DEM step would cost a
// collective a step): on several ranks an exception stops them all (stop_all) instead of
// leaving the others waiting in the next halo exchange; on one it propagates as it is.
template <class Step>
void step_or_stop_all(DemoRanks& ranks, Step&& step) {
  const std::string error = attempt(ranks, std::forward<Step>(step));
  if (!error.empty()) ranks.stop_all(error);
}

// One rank, no MPI.
std::unique_ptr<DemoRanks> single_rank();

// MPI_COMM_WORLD. `threads`: the in situ API will be called from a second thread while the DEM
// exchanges halos (--async), which needs MPI_THREAD_MULTIPLE; without it this throws UsageError
// on every rank. Finalizes MPI when destroyed. Null when built without MPI.
std::unique_ptr<DemoRanks> mpi_ranks(bool threads);

}  // namespace vki::apps
