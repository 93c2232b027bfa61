#pragma once
// Writes that never leave a half-written file behind: the data goes to a temporary file
// in the same directory, is flushed to disk, and is renamed over the target.
#include <cstddef>
#include <string>
#include <vector>

namespace rotorlab {

void write_file_atomically(const std::string& path, const std::string& contents);

// The same in pieces, for contents too large to assemble in memory first (a checkpoint
// streams its replay buffer): write() as often as needed, then commit(). A writer
// destroyed without commit() removes its temporary and leaves the target as it was.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void write(const void* data, size_t bytes);
  void commit();

 private:
  void flush();
  [[noreturn]] void fail(const std::string& what);
  std::string path_, tmp_;
  int fd_ = -1;
  std::vector<char> buffer_;  // small pieces gather here; large ones go straight to the file
  size_t buffered_ = 0;
};

}  // namespace rotorlab
