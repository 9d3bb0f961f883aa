#include "detector_lanes.hpp"

namespace lb {

DetectorLanes::DetectorLanes(std::size_t lanes) {
  threads_.reserve(lanes);
  for (std::size_t i = 0; i < lanes; ++i) threads_.emplace_back([this, i] { loop(i); });
}

DetectorLanes::~DetectorLanes() {
  {
    std::unique_lock<std::mutex> lock(m_);
    done_cv_.wait(lock, [&] { return running_ == 0; });
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void DetectorLanes::start(std::function<void(std::size_t)> job) {
  {
    std::lock_guard<std::mutex> lock(m_);
    job_ = std::move(job);
    running_ = threads_.size();
    error_ = nullptr;
    ++batch_;
  }
  batch_running_ = true;
  start_cv_.notify_all();
}

void DetectorLanes::wait() {
  if (!batch_running_) return;
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(m_);
    done_cv_.wait(lock, [&] { return running_ == 0; });
    error = error_;
  }
  batch_running_ = false;
  if (error) std::rethrow_exception(error);
}

void DetectorLanes::loop(std::size_t lane) {
  std::uint64_t seen = 0;
  for (;;) {
    std::function<void(std::size_t)>* job = nullptr;
    {
      std::unique_lock<std::mutex> lock(m_);
      start_cv_.wait(lock, [&] { return stop_ || batch_ != seen; });
      if (stop_) return;
      seen = batch_;
      job = &job_;  // not replaced before every lane has finished this batch
    }
    std::exception_ptr error;
    try {
      (*job)(lane);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m_);
    if (error && !error_) error_ = error;
    if (--running_ == 0) done_cv_.notify_all();
  }
}

}  // namespace lb
