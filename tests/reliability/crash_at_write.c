/* A crash at a chosen moment, for the crash-point tests: preloaded into rotorlab
 * (LD_PRELOAD), it kills the process with SIGKILL, as `kill -9` or a power cut would end
 * it, just before its k-th change to a file (k from ROTORLAB_CRASH_AT): a write to a file
 * (not to the standard streams), an fsync, a rename, a removal or a truncation. Without
 * ROTORLAB_CRASH_AT it changes nothing. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/types.h>
#include <unistd.h>

static long changes, crash_at = -2;

static void before_change(void) {
  if (crash_at == -2) {
    const char* k = getenv("ROTORLAB_CRASH_AT");
    crash_at = k ? atol(k) : -1;
  }
  if (++changes == crash_at) raise(SIGKILL);
}

#define REAL(name, type) ((type)dlsym(RTLD_NEXT, #name))

ssize_t write(int fd, const void* data, size_t n) {
  if (fd > 2) before_change();
  return REAL(write, ssize_t (*)(int, const void*, size_t))(fd, data, n);
}

ssize_t pwrite(int fd, const void* data, size_t n, off_t at) {
  before_change();
  return REAL(pwrite, ssize_t (*)(int, const void*, size_t, off_t))(fd, data, n, at);
}

int fsync(int fd) {
  before_change();
  return REAL(fsync, int (*)(int))(fd);
}

int fdatasync(int fd) {
  before_change();
  return REAL(fdatasync, int (*)(int))(fd);
}

int rename(const char* from, const char* to) {
  before_change();
  return REAL(rename, int (*)(const char*, const char*))(from, to);
}

int unlink(const char* path) {
  before_change();
  return REAL(unlink, int (*)(const char*))(path);
}

int remove(const char* path) {
  before_change();
  return REAL(remove, int (*)(const char*))(path);
}

int truncate(const char* path, off_t length) {
  before_change();
  return REAL(truncate, int (*)(const char*, off_t))(path, length);
}

int ftruncate(int fd, off_t length) {
  before_change();
  return REAL(ftruncate, int (*)(int, off_t))(fd, length);
}
