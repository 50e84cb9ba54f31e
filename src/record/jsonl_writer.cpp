#include "record/jsonl_writer.hpp"

#include <algorithm>

namespace rt {

JsonlWriterThread::JsonlWriterThread(const std::string& path, std::string sensor_id, std::size_t slots, std::size_t max_objects)
    : file_(path), sensor_id_(std::move(sensor_id)), slots_(std::max<std::size_t>(slots, 1)) {
  for (Slot& s : slots_) s.list.objects.reserve(max_objects);
  thread_ = std::thread([this] { run(); });
}

JsonlWriterThread::~JsonlWriterThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  queued_.notify_one();
  thread_.join();
}

bool JsonlWriterThread::submit(const ObjectList& list, double latency_ms) noexcept {
  if (failed_.load(std::memory_order_acquire)) return false;
  try {
    std::size_t slot = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (queued_n_ == slots_.size()) {
        waits_.fetch_add(1, std::memory_order_relaxed);
        freed_.wait(lock, [this] { return queued_n_ < slots_.size(); });
      }
      slot = (head_ + queued_n_) % slots_.size();
    }
    // The slot is this thread's until it is queued: the writer reads only
    // queued slots. A copy into reserved capacity does not allocate.
    Slot& s = slots_[slot];
    s.list.frame_seq = list.frame_seq;
    s.list.sensor_stamp_ns = list.sensor_stamp_ns;
    s.list.objects.assign(list.objects.begin(), list.objects.end());
    s.latency_ms = latency_ms;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++queued_n_;
    }
    queued_.notify_one();
  } catch (const std::exception&) {
    return false;  // out of memory for a list larger than reserved: this frame is not recorded
  }
  return !failed_.load(std::memory_order_acquire);
}

void JsonlWriterThread::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  freed_.wait(lock, [this] { return queued_n_ == 0; });
}

std::string JsonlWriterThread::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void JsonlWriterThread::run() noexcept {
  for (;;) {
    std::size_t slot = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      queued_.wait(lock, [this] { return queued_n_ > 0 || stop_; });
      if (queued_n_ == 0) return;  // stopped, and everything written
      slot = head_;
    }
    const Slot& s = slots_[slot];
    if (!failed_.load(std::memory_order_relaxed)) {
      if (file_.write(s.list, sensor_id_, s.latency_ms)) {
        lines_.fetch_add(1, std::memory_order_relaxed);
      } else {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = file_.error();
        failed_.store(true, std::memory_order_release);
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      head_ = (head_ + 1) % slots_.size();
      --queued_n_;
    }
    freed_.notify_all();
  }
}

}  // namespace rt
