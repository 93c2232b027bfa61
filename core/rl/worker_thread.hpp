#pragma once
// One persistent helper thread for fork-join work inside the training loop: start(f)
// offers it a task, wait() joins. Starting a thread per update would cost more than the
// update. With `enabled` false, or in a WebAssembly build without threads, tasks run inline.
//
// A task offered is taken by whichever thread gets to it first: when wait() finds it not
// yet started, the waiting thread runs it itself. With more runnable threads than cores
// (another program, the page's drawing) the helper may not get a core for milliseconds,
// and a join that waited for it would stall every update that long; taken back, the
// update costs at most what one thread would. Tasks compute the same numbers on either
// thread.
//
// Both sides spin for a while before they sleep: the training loop hands over a task every
// few tens of microseconds, and waking a sleeping thread costs about as much on a virtual
// machine (its idle CPU halts, and the wake-up goes through the hypervisor), which ate the
// whole gain of the second thread there. After kSpin without work the helper sleeps, so an
// idle trainer (evaluating, writing a checkpoint) does not hold a core. In the browser the
// page's drawing needs the cores that polling would take, so there both sides block.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace rotorlab {

class WorkerThread {
 public:
  explicit WorkerThread(bool enabled);
  ~WorkerThread();
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  bool enabled() const { return enabled_; }
  // Offers task(context) to the helper thread (runs it right here when disabled).
  void start(void (*task)(void*), void* context);
  // Returns once the task has run: here, if the helper has not taken it yet.
  void wait();
  // How many tasks wait() ran itself because the helper had not taken them.
  long taken_back() const { return taken_back_; }

 private:
#if defined(__EMSCRIPTEN__)
  static constexpr std::chrono::microseconds kSpin{0};
#else
  static constexpr std::chrono::microseconds kSpin{2000};
#endif
  void loop();

  bool enabled_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // idle -> offered (start) -> running (taken by either side) -> idle (done).
  enum State { idle, offered, running };
  bool take() {
    int expected = offered;
    return state_.compare_exchange_strong(expected, running, std::memory_order_acquire);
  }
  void finish();
  void (*task_)(void*) = nullptr;
  void* context_ = nullptr;
  std::atomic<int> state_{idle};
  std::atomic<bool> quit_{false};
  long taken_back_ = 0;
  std::thread thread_;
};

}  // namespace rotorlab
