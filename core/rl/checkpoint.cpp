#include "core/rl/checkpoint.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {
namespace {

constexpr char kMagic[] = "ROTORLAB-CHECKPOINT\n";
constexpr size_t kMagicSize = sizeof kMagic - 1;

// CRC-32 (IEEE, zlib's) by slicing by 8: eight table look-ups per 8 bytes, independent of
// each other, where the bytewise loop waits on one look-up per byte; a checkpoint holds
// tens of megabytes, so this is most of its save and load time otherwise.
uint32_t crc32_update(uint32_t crc, const void* data, size_t n) {
  static const std::array<std::array<uint32_t, 256>, 8> table = [] {
    std::array<std::array<uint32_t, 256>, 8> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i)
      for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xff];
    return t;
  }();
  const auto* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (; n >= 8; n -= 8, p += 8) {
    uint32_t lo, hi;
    std::memcpy(&lo, p, 4);  // little-endian, as every machine rotorlab builds for
    std::memcpy(&hi, p + 4, 4);
    lo ^= crc;
    crc = table[7][lo & 0xff] ^ table[6][(lo >> 8) & 0xff] ^ table[5][(lo >> 16) & 0xff] ^ table[4][lo >> 24] ^
          table[3][hi & 0xff] ^ table[2][(hi >> 8) & 0xff] ^ table[1][(hi >> 16) & 0xff] ^ table[0][hi >> 24];
  }
  for (; n > 0; --n, ++p) crc = table[0][(crc ^ *p) & 0xff] ^ (crc >> 8);
  return ~crc;
}

size_t state_size(Td3& td3) {
  size_t n = 0;
  td3.for_each_state([&](void*, size_t bytes) { n += bytes; });
  return n;
}

template <class T>
void append_pod(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

uint32_t checkpoint_crc32(const void* data, size_t n) { return crc32_update(0, data, n); }


// The checkpoint's bytes in order, each piece handed to `sink(data, bytes)` as it comes,
// so a file gets the replay buffer without a copy of it in memory.
template <class Sink>
void write_checkpoint(Td3& td3, const std::string& run_id, Sink&& sink) {
  uint32_t crc = 0;
  const auto put = [&](const void* data, size_t bytes) {
    crc = crc32_update(crc, data, bytes);
    sink(data, bytes);
  };
  const std::string config = training_config_to_json(td3.config()).dump();
  std::string header;
  header.append(kMagic, kMagicSize);
  append_pod(header, kCheckpointVersion);
  append_pod(header, static_cast<uint64_t>(config.size()));
  header += config;
  append_pod(header, static_cast<uint64_t>(run_id.size()));
  header += run_id;
  append_pod(header, static_cast<uint64_t>(state_size(td3)));
  put(header.data(), header.size());
  td3.for_each_state(put);
  sink(&crc, sizeof crc);
}

std::string checkpoint_bytes(Td3& td3, const std::string& run_id) {
  std::string out;
  out.reserve(state_size(td3) + (1 << 14));
  write_checkpoint(td3, run_id, [&](const void* data, size_t bytes) { out.append(static_cast<const char*>(data), bytes); });
  return out;
}

std::unique_ptr<Td3> checkpoint_from_bytes(const std::string& bytes, std::string* run_id) {
  size_t at = 0;
  const auto need = [&](size_t n, const char* what) {
    if (bytes.size() - at < n)
      throw CheckpointError(std::string("checkpoint is truncated: it ends inside the ") + what + " (" +
                            std::to_string(bytes.size()) + " bytes)");
  };
  const auto read_u64 = [&](const char* what) {
    need(8, what);
    uint64_t v;
    std::memcpy(&v, bytes.data() + at, 8);
    at += 8;
    return v;
  };
  if (bytes.size() < kMagicSize || bytes.compare(0, kMagicSize, kMagic) != 0)
    throw CheckpointError("not a rotorlab checkpoint (the file does not start with ROTORLAB-CHECKPOINT)");
  at = kMagicSize;
  need(4, "version");
  uint32_t version;
  std::memcpy(&version, bytes.data() + at, 4);
  at += 4;
  if (version != kCheckpointVersion && version != 1)
    throw CheckpointError("checkpoint format version " + std::to_string(version) + " is not supported (this build reads " +
                          std::to_string(kCheckpointVersion) + ")");
  const uint64_t config_size = read_u64("configuration size");
  need(config_size, "configuration");
  const std::string config_text = bytes.substr(at, config_size);
  at += config_size;
  std::string identity;
  if (version >= 2) {
    const uint64_t identity_size = read_u64("run identity size");
    need(identity_size, "run identity");
    identity = bytes.substr(at, identity_size);
    at += identity_size;
  }
  const uint64_t state = read_u64("state size");
  if (state > bytes.size() - at || bytes.size() - at - state < 4)  // without overflow for any stored size
    throw CheckpointError("checkpoint is truncated: it ends inside the training state (" + std::to_string(bytes.size()) +
                          " bytes)");
  uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + at + state, 4);
  if (bytes.size() != at + state + 4)
    throw CheckpointError("checkpoint has " + std::to_string(bytes.size() - at - state - 4) +
                          " unexpected bytes after its end");
  if (crc32_update(0, bytes.data(), at + state) != stored_crc)
    throw CheckpointError("checkpoint is corrupted (checksum mismatch)");

  TrainingConfig config;
  try {
    config = saved_training_config_from_json(parse_json(config_text));
  } catch (const std::exception& e) {
    throw CheckpointError(std::string("checkpoint configuration is invalid: ") + e.what());
  }
  // The state holds the replay buffer (at least 23 floats a record) and the networks with
  // their optimiser moments: a state smaller than that cannot match, and the run it
  // describes is not built (a crafted header could ask for gigabytes).
  const double records = static_cast<double>(config.td3.total_steps) * 1.25;
  const double hidden = config.td3.hidden_units;
  if (static_cast<double>(state) < records * 23 * 4 + 12 * hidden * hidden * 4)
    throw CheckpointError("checkpoint state (" + std::to_string(state) + " bytes) is too small for its configuration");
  auto td3 = std::make_unique<Td3>(config);
  if (state_size(*td3) != state)
    throw CheckpointError("checkpoint state (" + std::to_string(state) + " bytes) does not match its configuration (" +
                          std::to_string(state_size(*td3)) + " bytes expected)");
  size_t offset = at;
  td3->for_each_state([&](void* data, size_t n) {
    std::memcpy(data, bytes.data() + offset, n);
    offset += n;
  });
  // A run that diverged must not come back as a policy that prints normal-looking numbers.
  if (!all_finite(td3->actor()) || !all_finite(td3->actor_target())) throw CheckpointError("checkpoint holds non-finite network weights: the run diverged before it was saved");
  if (run_id) *run_id = identity;
  return td3;
}

void save_checkpoint(Td3& td3, const std::string& path, const std::string& run_id) {
  AtomicFileWriter file(path);
  write_checkpoint(td3, run_id, [&](const void* data, size_t bytes) { file.write(data, bytes); });
  file.commit();
}

std::unique_ptr<Td3> load_checkpoint(const std::string& path, std::string* run_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint " + path);
  // One read of the whole file: a checkpoint is tens of megabytes.
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  if (size > 0) {
    bytes.resize(static_cast<size_t>(size));
    in.read(bytes.data(), size);
    bytes.resize(static_cast<size_t>(in.gcount()));
  } else {  // not a regular file (a pipe): read what comes
    in.clear();
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  try {
    return checkpoint_from_bytes(bytes, run_id);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path + ": " + e.what());
  }
}

}  // namespace rotorlab
