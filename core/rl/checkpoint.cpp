#include "core/rl/checkpoint.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/util/atomic_file.hpp"

namespace rotorlab {
namespace {

constexpr char kMagic[] = "ROTORLAB-CHECKPOINT\n";
constexpr size_t kMagicSize = sizeof kMagic - 1;

uint32_t crc32_update(uint32_t crc, const void* data, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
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

std::string checkpoint_bytes(Td3& td3) {
  const std::string config = training_config_to_json(td3.config()).dump();
  const uint64_t state = state_size(td3);
  std::string out;
  out.reserve(kMagicSize + 4 + 8 + config.size() + 8 + state + 4);
  out.append(kMagic, kMagicSize);
  append_pod(out, kCheckpointVersion);
  append_pod(out, static_cast<uint64_t>(config.size()));
  out += config;
  append_pod(out, state);
  td3.for_each_state([&](void* data, size_t bytes) { out.append(static_cast<const char*>(data), bytes); });
  append_pod(out, crc32_update(0, out.data(), out.size()));
  return out;
}

std::unique_ptr<Td3> checkpoint_from_bytes(const std::string& bytes) {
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
  if (version != kCheckpointVersion)
    throw CheckpointError("checkpoint format version " + std::to_string(version) + " is not supported (this build reads " +
                          std::to_string(kCheckpointVersion) + ")");
  const uint64_t config_size = read_u64("configuration size");
  need(config_size, "configuration");
  const std::string config_text = bytes.substr(at, config_size);
  at += config_size;
  const uint64_t state = read_u64("state size");
  need(state + 4, "training state");
  uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + at + state, 4);
  if (bytes.size() != at + state + 4)
    throw CheckpointError("checkpoint has " + std::to_string(bytes.size() - at - state - 4) +
                          " unexpected bytes after its end");
  if (crc32_update(0, bytes.data(), at + state) != stored_crc)
    throw CheckpointError("checkpoint is corrupted (checksum mismatch)");

  TrainingConfig config;
  try {
    config = training_config_from_json(nlohmann::json::parse(config_text));
  } catch (const std::exception& e) {
    throw CheckpointError(std::string("checkpoint configuration is invalid: ") + e.what());
  }
  auto td3 = std::make_unique<Td3>(config);
  if (state_size(*td3) != state)
    throw CheckpointError("checkpoint state (" + std::to_string(state) + " bytes) does not match its configuration (" +
                          std::to_string(state_size(*td3)) + " bytes expected)");
  size_t offset = at;
  td3->for_each_state([&](void* data, size_t n) {
    std::memcpy(data, bytes.data() + offset, n);
    offset += n;
  });
  return td3;
}

void save_checkpoint(Td3& td3, const std::string& path) { write_file_atomically(path, checkpoint_bytes(td3)); }

std::unique_ptr<Td3> load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint " + path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return checkpoint_from_bytes(bytes);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path + ": " + e.what());
  }
}

}  // namespace rotorlab
