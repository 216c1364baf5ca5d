#pragma once
// The consumer side of pipeline::OrderedInputs in a component's worker thread.
#include <condition_variable>
#include <mutex>

namespace lmsckf::dds {

/// Waits on `cv` (with `m` guarding `inputs` and `stop`) until an event is
/// released (true, in `ev`) or `stop` is set (false). Wakes at the inputs'
/// timeout deadline so that a frame whose IMU never comes is released by the timeout.
template <typename Inputs>
bool waitForEvent(Inputs& inputs, std::mutex& m, std::condition_variable& cv, const bool& stop,
                  typename Inputs::Event& ev) {
  std::unique_lock<std::mutex> lock(m);
  for (;;) {
    if (stop) return false;
    if (inputs.pop(ev)) return true;
    if (auto d = inputs.deadline())
      cv.wait_until(lock, *d);
    else
      cv.wait(lock);
  }
}

}  // namespace lmsckf::dds
