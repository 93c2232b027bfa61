#pragma once
// One persistent helper thread for fork-join work inside the training loop: start(f)
// hands it a task, wait() joins. Starting a thread per update would cost more than the
// update. With `enabled` false, or in a WebAssembly build without threads, tasks run inline.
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
  // Runs task(context) on the helper thread (or right here when disabled).
  void start(void (*task)(void*), void* context);
  void wait();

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
  void (*task_)(void*) = nullptr;
  void* context_ = nullptr;
  std::atomic<bool> busy_{false}, quit_{false};
  std::thread thread_;
};

}  // namespace rotorlab
