// Fuzz target: the checkpoint reader (`--resume`, eval, export, the page's upload). Each
// input is read as it is (the checksum rejects almost every mutation) and once more with
// its checksum repaired, so that the fields behind it are fuzzed too.
#include <cstring>

#include "core/rl/checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void load(const std::string& bytes) {
  try {
    rotorlab::checkpoint_from_bytes(bytes);
  } catch (const rotorlab::CheckpointError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes = fuzz::text(data, size);
  load(bytes);
  if (bytes.size() >= 4) {
    const uint32_t crc = rotorlab::checkpoint_crc32(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
    load(bytes);
  }
  return 0;
}
