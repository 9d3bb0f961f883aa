#pragma once
// Persistent threads that run one frame's detectors side by side while the runner goes on with
// the simulation (docs/performance.md, "The default run"). Lane i always runs job i on the same
// thread, so a detector's state never moves between threads (oneDNN's scratchpad is per thread:
// a primitive must run on the thread it was made on), and each detector sees its frames in
// order: the outputs are those of the serial loop, byte for byte.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lb {

class DetectorLanes {
 public:
  explicit DetectorLanes(std::size_t lanes);
  ~DetectorLanes();  // waits for the running batch and joins the threads
  DetectorLanes(const DetectorLanes&) = delete;
  DetectorLanes& operator=(const DetectorLanes&) = delete;

  // Starts job(i) on lane i, for every lane, and returns at once. The previous batch must have
  // been waited for.
  void start(std::function<void(std::size_t)> job);
  // Waits for the batch started last (none: returns at once); rethrows the first exception a
  // lane's job threw.
  void wait();
  bool busy() const { return batch_running_; }

 private:
  void loop(std::size_t lane);

  std::mutex m_;
  std::condition_variable start_cv_, done_cv_;
  std::function<void(std::size_t)> job_;
  std::uint64_t batch_ = 0;     // batches started
  std::size_t running_ = 0;     // lanes still on the current batch
  bool batch_running_ = false;  // started and not yet waited for (the caller's view)
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace lb
