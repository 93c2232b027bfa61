// The checkpoint file format (core/rl/checkpoint.hpp): named sections holding only the
// replay records written, version 2 files (the whole ring in one piece) still loading and
// resuming bit for bit, and a truncated, corrupted, foreign or mismatched file refused
// saying which (a layout mismatch naming its section).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/rl/checkpoint.hpp"
#include "core/rl/td3.hpp"

#include "tests/nn_test_support.hpp"

using namespace rotorlab;

namespace {

TrainingConfig small_config() {
  TrainingConfig c;
  c.total_steps = 4000;
  c.td3.critic_warmup = 500;
  c.td3.actor_warmup = 1000;
  c.td3.batch_size = 32;
  c.seed = 3;
  return c;
}

using nn::test::parameters;

template <class T>
void append(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// A version 2 file, as the builds before sections wrote it: the state in one piece with
// the whole replay ring, records before counters.
std::string version_2_bytes(Td3& td3, const std::string& run_id) {
  const std::string config = training_config_to_json(td3.config()).dump();
  std::string state;
  td3.for_each_state([&](const char*, void* data, size_t n) { state.append(static_cast<const char*>(data), n); },
                     ReplayBuffer::Layout::whole);
  std::string out = "ROTORLAB-CHECKPOINT\n";
  append(out, uint32_t{2});
  append(out, static_cast<uint64_t>(config.size()));
  out += config;
  append(out, static_cast<uint64_t>(run_id.size()));
  out += run_id;
  append(out, static_cast<uint64_t>(state.size()));
  out += state;
  append(out, checkpoint_crc32(out.data(), out.size()));
  return out;
}

// Replaces `from` by `to` (same length) in the table of sections and fixes the checksum.
std::string with_section_renamed(std::string bytes, const std::string& from, const std::string& to) {
  const size_t at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  bytes.replace(at, from.size(), to);
  const uint32_t crc = checkpoint_crc32(bytes.data(), bytes.size() - 4);
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  return bytes;
}

std::string error_loading(const std::string& bytes) {
  try {
    checkpoint_from_bytes(bytes);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CheckpointFormat, StoresOnlyTheReplayRecordsWritten) {
  Td3 young(small_config()), older(small_config());
  young.run(500);
  older.run(2500);
  const size_t ring = young.replay_buffer().capacity();
  const size_t a = checkpoint_bytes(young).size(), b = checkpoint_bytes(older).size();
  // Each record costs the same, whatever the ring's capacity: 2000 more records, 2000x.
  const double per_record = static_cast<double>(b - a) / 2000;
  EXPECT_GT(per_record, 23 * 4);  // at least its 18 state values, action and reward
  EXPECT_LT(per_record, 64 * 4);
  EXPECT_LT(static_cast<double>(a), per_record * static_cast<double>(ring) / 2);
}

TEST(CheckpointFormat, AVersion2FileLoadsAndResumesBitForBit) {
  Td3 straight(small_config()), saved(small_config());
  straight.run(4000);
  saved.run(1700);
  std::string id;
  const auto resumed = checkpoint_from_bytes(version_2_bytes(saved, "run-abc"), &id);
  EXPECT_EQ(id, "run-abc");
  EXPECT_EQ(resumed->step(), 1700);
  const Td3& loaded = dynamic_cast<const Td3&>(*resumed);  // make_trainer's choice for TD3
  EXPECT_EQ(loaded.replay_buffer().size(), saved.replay_buffer().size());
  resumed->run(2300);
  EXPECT_EQ(parameters(loaded.actor()), parameters(straight.actor()));
  EXPECT_EQ(parameters(loaded.actor_target()), parameters(straight.actor_target()));
  // And what it saves now is a version 3 file that loads the same run.
  const std::string again = checkpoint_bytes(*resumed);
  EXPECT_EQ(again.compare(20, 4, std::string("\x03\0\0\0", 4)), 0);
  EXPECT_EQ(parameters(dynamic_cast<const Td3&>(*checkpoint_from_bytes(again)).actor()), parameters(straight.actor()));
}

TEST(CheckpointFormat, ALayoutMismatchNamesTheSection) {
  Td3 td3(small_config());
  td3.run(800);
  const std::string bytes = checkpoint_bytes(td3);
  // critic_1 and critic_2 have the same length: swapped names are out of order.
  const std::string swapped = with_section_renamed(bytes, "critic_1", "critic_9");
  EXPECT_NE(error_loading(swapped).find("has section critic_9 where this build expects critic_1"), std::string::npos)
      << error_loading(swapped);
  const std::string unknown = with_section_renamed(bytes, "curriculum", "curriculuX");
  EXPECT_NE(error_loading(unknown).find("curriculuX"), std::string::npos) << error_loading(unknown);
}

TEST(CheckpointFormat, ASectionOfTheWrongSizeIsNamed) {
  // A model's randomisation adds the environment's draw to its section: the same file with
  // a configuration that does not randomise has an environment section too long.
  TrainingConfig c = small_config();
  c.mdp.randomisation.mass = 0.1f;
  c.mdp.randomisation.privileged = false;  // the critics' input stays as it is
  Td3 randomised(c);
  randomised.run(300);
  std::string bytes = checkpoint_bytes(randomised);
  const size_t at = bytes.find("\"mass\":", bytes.find("\"randomisation\""));
  ASSERT_NE(at, std::string::npos);
  const size_t value = at + 7, end = bytes.find_first_of(",}", value);
  ASSERT_GT(end - value, 2u);
  bytes.replace(value, end - value, "0." + std::string(end - value - 2, '0'));
  const uint32_t crc = checkpoint_crc32(bytes.data(), bytes.size() - 4);
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  EXPECT_NE(error_loading(bytes).find("checkpoint section environment holds"), std::string::npos) << error_loading(bytes);
}

TEST(CheckpointFormat, ReplayCountersThatDoNotFitTheRingAreRefused) {
  Td3 td3(small_config());
  td3.run(600);
  std::string bytes = checkpoint_bytes(td3);
  // The replay buffer's section starts with head, size, transitions (int64 each); it is
  // the last section, so its records end 4 bytes (the checksum) before the file does.
  const size_t records = static_cast<size_t>(td3.replay_buffer().size());
  const size_t record_bytes = (18 + td3.mdp().privileged_observation_dim() + 4 + 1) * 4 + 4 + 1;
  const size_t counters = bytes.size() - 4 - records * record_bytes - 24;
  int64_t head;
  std::memcpy(&head, bytes.data() + counters, 8);
  ASSERT_EQ(head, td3.replay_buffer().head());
  const int64_t beyond = td3.replay_buffer().capacity() + 5;
  std::memcpy(bytes.data() + counters, &beyond, 8);
  const uint32_t crc = checkpoint_crc32(bytes.data(), bytes.size() - 4);
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  EXPECT_NE(error_loading(bytes).find("replay_buffer: replay buffer counters (head " + std::to_string(beyond)),
            std::string::npos)
      << error_loading(bytes);
}

TEST(CheckpointFormat, ADeviceIsNotReadAsACheckpoint) {
  try {
    load_checkpoint("/dev/zero");
    FAIL() << "read /dev/zero";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero is not a regular file"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFormat, TruncatedCorruptedAndForeignFilesAreRefused) {
  TrainingConfig c = small_config();
  c.total_steps = 2000;
  Td3 td3(c);
  td3.run(500);
  const std::string bytes = checkpoint_bytes(td3);
  EXPECT_NE(error_loading(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(error_loading(bytes.substr(0, 30)).find("truncated"), std::string::npos);
  std::string corrupted = bytes;
  corrupted[bytes.size() / 2] ^= 0x40;
  EXPECT_NE(error_loading(corrupted).find("corrupted"), std::string::npos);
  EXPECT_NE(error_loading("hello world").find("not a rotorlab checkpoint"), std::string::npos);
  std::string future = bytes;
  future[20] = 9;  // version field
  EXPECT_NE(error_loading(future).find("version 9 is not supported"), std::string::npos) << error_loading(future);
  EXPECT_NE(error_loading(bytes + "x").find("unexpected bytes"), std::string::npos);
  try {
    load_checkpoint("/nonexistent/checkpoint");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open checkpoint"), std::string::npos);
  }
}
