// The JSON-lines recording of object lists on a writer thread of its own.
//
// The tracking thread hands each list over (a copy into one of a fixed number
// of buffers, allocated at start) and goes on; the writer thread formats the
// lines and writes them, in the order handed over. The queue is bounded: when
// every buffer is taken (the disk or the formatting is slower than the frames)
// the tracking thread waits for the oldest to be written, so nothing is lost
// and the order is kept, and each such wait is counted (waits()).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/object_list.hpp"
#include "record/jsonl.hpp"

namespace rt {

class JsonlWriterThread {
 public:
  // Opens (appends to) `path`: throws std::runtime_error if it cannot. `slots`
  // lists can wait to be written, each with room for `max_objects` objects.
  JsonlWriterThread(const std::string& path, std::string sensor_id, std::size_t slots, std::size_t max_objects);
  // Writes every list still queued, then ends the thread.
  ~JsonlWriterThread();
  JsonlWriterThread(const JsonlWriterThread&) = delete;
  JsonlWriterThread& operator=(const JsonlWriterThread&) = delete;

  // Queues one list (called from one thread, the tracking thread). Returns
  // false once the recording has stopped (a failed write: error()).
  bool submit(const ObjectList& list, double latency_ms) noexcept;
  // Blocks until every list queued so far is written.
  void drain();

  // Submits that found every buffer taken and waited for the writer.
  std::uint64_t waits() const noexcept { return waits_.load(std::memory_order_relaxed); }
  // Lines written to the file.
  std::uint64_t lines() const noexcept { return lines_.load(std::memory_order_relaxed); }
  bool ok() const noexcept { return !failed_.load(std::memory_order_acquire); }
  // Why the recording stopped ("" while it runs).
  std::string error() const;

 private:
  void run() noexcept;

  struct Slot {
    ObjectList list;
    double latency_ms = 0.0;
  };
  JsonlRecorder file_;  // the writer thread's once the thread runs
  std::string sensor_id_;
  std::vector<Slot> slots_;
  mutable std::mutex mutex_;
  std::condition_variable queued_, freed_;
  std::size_t head_ = 0;      // oldest queued slot (mutex_)
  std::size_t queued_n_ = 0;  // slots queued or being written (mutex_)
  bool stop_ = false;         // (mutex_)
  std::string error_;         // (mutex_)
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> waits_{0}, lines_{0};
  std::thread thread_;
};

}  // namespace rt
