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

// Spins until done() or until `limit` has passed; true when done() held. It yields the
// core on each turn: when more threads than cores want to run (two trainings at once), a
// spinning thread would otherwise hold the core the thread it waits for needs.
template <class Done>
bool spin_until(Done done, std::chrono::microseconds limit) {
  if (limit.count() == 0) return done();
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (unsigned i = 1;; ++i) {
    if (done()) return true;
    std::this_thread::yield();
    if (i % 16 == 0 && std::chrono::steady_clock::now() > deadline) return done();
  }
}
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
  task_ = task;
  context_ = context;
  {
    // Under the mutex, so that a helper between its check and its sleep cannot miss it.
    std::lock_guard<std::mutex> lock(mutex_);
    state_.store(offered, std::memory_order_release);
  }
  wake_.notify_one();
}

void WorkerThread::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.store(idle, std::memory_order_release);
  }
  done_.notify_one();
}

void WorkerThread::wait() {
  if (!enabled_) return;
  if (take()) {
    ++taken_back_;
    task_(context_);
    state_.store(idle, std::memory_order_release);
    return;
  }
  const auto done = [this] { return state_.load(std::memory_order_acquire) == idle; };
  if (spin_until(done, kSpin)) return;
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, done);
}

void WorkerThread::loop() {
  for (;;) {
    const auto has_work = [this] { return state_.load(std::memory_order_acquire) == offered || quit_.load(); };
    if (!spin_until(has_work, kSpin)) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, has_work);
    }
    if (quit_.load()) return;
    if (!take()) continue;  // the waiting thread took it back
    task_(context_);
    finish();
  }
}

}  // namespace rotorlab
