#include <memory>

#include <tbb/global_control.h>

#include "cli/commands.h"

namespace jcsweep::cli {

struct ThreadLimit::Impl {
  tbb::global_control control;
};

ThreadLimit::ThreadLimit(int threads) {
  if (threads > 0) {
    impl_ = new Impl{tbb::global_control(tbb::global_control::max_allowed_parallelism,
                                         static_cast<std::size_t>(threads))};
  }
}

ThreadLimit::~ThreadLimit() { delete impl_; }

void AddThreadsOption(CLI::App& sub, GlobalOptions& global) {
  sub.add_option("--threads", global.threads, "worker threads for the oneTBB pool (0: all cores)")
      ->check(CLI::Range(0, 4096));
}

}  // namespace jcsweep::cli
