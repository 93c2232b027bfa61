#include "core/rl/checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <vector>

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

// The state's named sections in order (consecutive pieces of one name), with their sizes.
struct Section {
  std::string name;
  uint64_t bytes;
};
std::vector<Section> state_sections(Trainer& trainer) {
  std::vector<Section> out;
  trainer.for_each_state([&](const char* name, void*, size_t bytes) {
    if (out.empty() || out.back().name != name) out.push_back({name, 0});
    out.back().bytes += bytes;
  });
  return out;
}

template <class T>
void append_pod(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Section names and counts a version 3 file may declare: far more than any build writes,
// few enough that a crafted table of contents costs nothing to read.
constexpr uint32_t kMaxSections = 256;
constexpr uint32_t kMaxSectionName = 64;
}  // namespace

uint32_t checkpoint_crc32(const void* data, size_t n) { return crc32_update(0, data, n); }


// The checkpoint's bytes in order, each piece handed to `sink(data, bytes)` as it comes,
// so a file gets the replay buffer without a copy of it in memory.
template <class Sink>
void write_checkpoint(Trainer& trainer, const std::string& run_record, Sink&& sink) {
  uint32_t crc = 0;
  const auto put = [&](const void* data, size_t bytes) {
    crc = crc32_update(crc, data, bytes);
    sink(data, bytes);
  };
  const std::string config = training_config_to_json(trainer.config()).dump();
  std::string header;
  header.append(kMagic, kMagicSize);
  append_pod(header, kCheckpointVersion);
  append_pod(header, static_cast<uint64_t>(config.size()));
  header += config;
  append_pod(header, static_cast<uint64_t>(run_record.size()));
  header += run_record;
  const std::vector<Section> sections = state_sections(trainer);
  append_pod(header, static_cast<uint32_t>(sections.size()));
  for (const Section& section : sections) {
    append_pod(header, static_cast<uint32_t>(section.name.size()));
    header += section.name;
    append_pod(header, section.bytes);
  }
  put(header.data(), header.size());
  trainer.for_each_state([&](const char*, void* data, size_t bytes) { put(data, bytes); });
  sink(&crc, sizeof crc);
}

std::string checkpoint_bytes(Trainer& trainer, const std::string& run_record) {
  std::string out;
  size_t state = 0;
  for (const Section& section : state_sections(trainer)) state += section.bytes;
  out.reserve(state + (1 << 14));
  write_checkpoint(trainer, run_record, [&](const void* data, size_t bytes) { out.append(static_cast<const char*>(data), bytes); });
  return out;
}

namespace {

TrainingConfig checkpoint_config(const std::string& text) {
  try {
    return saved_training_config_from_json(parse_json(text));
  } catch (const std::exception& e) {
    throw CheckpointError(std::string("checkpoint configuration is invalid: ") + e.what());
  }
}

// The run a checkpoint's configuration describes, built to be loaded into.
std::unique_ptr<Trainer> build_run(const TrainingConfig& config) {
  try {
    return make_trainer(config);
  } catch (const std::bad_alloc&) {
    throw CheckpointError("checkpoint configuration (total_steps " + std::to_string(config.total_steps) +
                          ") needs a larger replay buffer than this machine can allocate");
  }
}

// Versions 1 and 2: the state in one piece of `size` bytes at `data`, the whole ring in it.
void load_whole_state(Trainer& trainer, const std::string& bytes, size_t data, uint64_t size) {
  uint64_t expected = 0;
  trainer.for_each_state([&](const char*, void*, size_t n) { expected += n; }, ReplayBuffer::Layout::whole);
  if (expected != size)
    throw CheckpointError("checkpoint state (" + std::to_string(size) + " bytes) does not match its configuration (" +
                          std::to_string(expected) + " bytes expected)");
  try {
    trainer.for_each_state(
        [&](const char*, void* out, size_t n) {
          std::memcpy(out, bytes.data() + data, n);
          data += n;
        },
        ReplayBuffer::Layout::whole);
  } catch (const std::invalid_argument& e) {  // the replay buffer's counters
    throw CheckpointError(std::string("checkpoint replay buffer: ") + e.what());
  }
}

// Version 3: the state as named sections, each loaded into the part of the run of that
// name; a section whose name, order or size differs from this build's layout is an
// error naming it. `data` is where the sections' bytes start, `toc` their table.
void load_sections(Trainer& trainer, const std::string& bytes, size_t data, const std::vector<Section>& toc) {
  size_t index = 0, used = 0, offset = data;  // the current section, bytes of it loaded
  const char* current = nullptr;               // this build's current section
  const auto finish = [&] {
    if (used != toc[index].bytes)
      throw CheckpointError("checkpoint section " + toc[index].name + " holds " + std::to_string(toc[index].bytes) +
                            " bytes where this build's layout has " + std::to_string(used));
    offset += toc[index].bytes;
  };
  try {
    trainer.for_each_state([&](const char* name, void* out, size_t n) {
      if (!current || std::strcmp(current, name) != 0) {
        if (current) finish(), ++index;
        current = name;
        used = 0;
        if (index == toc.size())
          throw CheckpointError(std::string("checkpoint has no section ") + name + " (it ends after " +
                                (index ? toc[index - 1].name : std::string("its table")) + ")");
        if (toc[index].name != name)
          throw CheckpointError("checkpoint has section " + toc[index].name + " where this build expects " + name);
      }
      if (n > toc[index].bytes - used)
        throw CheckpointError("checkpoint section " + toc[index].name + " holds " + std::to_string(toc[index].bytes) +
                              " bytes, fewer than this build's layout needs");
      std::memcpy(out, bytes.data() + offset + used, n);
      used += n;
    });
  } catch (const std::invalid_argument& e) {  // the replay buffer's counters
    throw CheckpointError(std::string("checkpoint section replay_buffer: ") + e.what());
  }
  finish();
  if (index + 1 != toc.size())
    throw CheckpointError("checkpoint has a section " + toc[index + 1].name + " this build does not know");
}

}  // namespace

std::unique_ptr<Trainer> checkpoint_from_bytes(const std::string& bytes, std::string* run_record) {
  size_t at = 0;
  const auto need = [&](size_t n, const char* what) {
    if (bytes.size() - at < n)
      throw CheckpointError(std::string("checkpoint is truncated: it ends inside the ") + what + " (" +
                            std::to_string(bytes.size()) + " bytes)");
  };
  const auto read_pod = [&](auto value, const char* what) {
    need(sizeof value, what);
    std::memcpy(&value, bytes.data() + at, sizeof value);
    at += sizeof value;
    return value;
  };
  const auto read_text = [&](uint64_t n, const char* what) {
    need(n, what);
    std::string text = bytes.substr(at, n);
    at += n;
    return text;
  };
  if (bytes.size() < kMagicSize || bytes.compare(0, kMagicSize, kMagic) != 0)
    throw CheckpointError("not a rotorlab checkpoint (the file does not start with ROTORLAB-CHECKPOINT)");
  at = kMagicSize;
  const uint32_t version = read_pod(uint32_t{}, "version");
  if (version < 1 || version > kCheckpointVersion)
    throw CheckpointError("checkpoint format version " + std::to_string(version) + " is not supported (this build reads " +
                          "1 to " + std::to_string(kCheckpointVersion) + ")");
  const std::string config_text = read_text(read_pod(uint64_t{}, "configuration size"), "configuration");
  const std::string record = version >= 2 ? read_text(read_pod(uint64_t{}, "run record size"), "run record") : "";
  // Versions 1 and 2: the state in one piece, its size first.
  uint64_t state = version < 3 ? read_pod(uint64_t{}, "state size") : 0;
  std::vector<Section> toc;
  if (version >= 3) {
    const uint32_t count = read_pod(uint32_t{}, "table of sections");
    if (count == 0 || count > kMaxSections)
      throw CheckpointError("checkpoint declares " + std::to_string(count) + " sections (at most " +
                            std::to_string(kMaxSections) + ")");
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t length = read_pod(uint32_t{}, "table of sections");
      if (length == 0 || length > kMaxSectionName)
        throw CheckpointError("checkpoint section " + std::to_string(i + 1) + " has a name of " + std::to_string(length) +
                              " bytes (1 to " + std::to_string(kMaxSectionName) + ")");
      std::string name = read_text(length, "table of sections");
      const uint64_t size = read_pod(uint64_t{}, "table of sections");
      if (size > bytes.size()) throw CheckpointError("checkpoint is truncated: it ends inside section " + name);
      state += size;  // no overflow: each term is at most the file's size, and there are few
      toc.push_back({std::move(name), size});
    }
  }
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
  const TrainingConfig config = checkpoint_config(config_text);
  if (version < 3) {
    // The whole ring was stored (at least 23 floats a record) with the networks and their
    // optimiser moments: a state smaller than that cannot match, and the run it describes
    // is not built (a crafted header could ask for gigabytes).
    const double records = static_cast<double>(config.total_steps) * 1.25;
    const double hidden = config.hidden_units;
    if (static_cast<double>(state) < records * 23 * 4 + 12 * hidden * hidden * 4)
      throw CheckpointError("checkpoint state (" + std::to_string(state) + " bytes) is too small for its configuration");
  }
  std::unique_ptr<Trainer> trainer = build_run(config);
  if (version >= 3) load_sections(*trainer, bytes, at, toc);
  else load_whole_state(*trainer, bytes, at, state);
  // A run that diverged must not come back as a policy that prints normal-looking numbers.
  if (!trainer->finite()) throw CheckpointError("checkpoint holds non-finite network weights: the run diverged before it was saved");
  if (run_record) *run_record = record;
  return trainer;
}

void save_checkpoint(Trainer& trainer, const std::string& path, const std::string& run_record) {
  AtomicFileWriter file(path);
  write_checkpoint(trainer, run_record, [&](const void* data, size_t bytes) { file.write(data, bytes); });
  file.commit();
}

std::unique_ptr<Trainer> load_checkpoint(const std::string& path, std::string* run_record) {
  // A checkpoint is a file `train` wrote; a device or pipe (/dev/zero) would be read forever.
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
    throw CheckpointError("checkpoint " + path + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint " + path);
  // One read of the whole file: a checkpoint is tens of megabytes.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  std::string bytes(static_cast<size_t>(std::max<std::streamoff>(size, 0)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(in.gcount()));
  try {
    return checkpoint_from_bytes(bytes, run_record);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path + ": " + e.what());
  }
}

}  // namespace rotorlab
