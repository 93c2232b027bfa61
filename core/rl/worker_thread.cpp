#include "core/rl/worker_thread.hpp"

namespace rotorlab {

namespace {
// A WebAssembly module built without pthreads cannot start a thread; its tasks run inline,
// which computes the same numbers (a flag in a loaded checkpoint only says where they ran).
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
constexpr bool kThreadsAvailable = false;
#else
constexpr bool kThreadsAvailable = true;
#endif
}  // namespace

WorkerThread::WorkerThread(bool enabled) : enabled_(enabled && kThreadsAvailable) {
  if (enabled_) thread_ = std::thread([this] { loop(); });
}

WorkerThread::~WorkerThread() {
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void WorkerThread::start(void (*task)(void*), void* context) {
  if (!enabled_) {
    task(context);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = task;
    context_ = context;
    busy_ = true;
  }
  wake_.notify_one();
}

void WorkerThread::wait() {
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
}

void WorkerThread::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return busy_ || quit_; });
    if (quit_) return;
    lock.unlock();
    task_(context_);
    lock.lock();
    busy_ = false;
    done_.notify_one();
  }
}

}  // namespace rotorlab
