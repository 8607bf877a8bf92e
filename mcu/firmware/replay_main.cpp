// SPDX-License-Identifier: MIT
// The replay firmware: reads a host recording (mcu/recording.md) through semihosting, feeds
// each robot's recorded senses to this image's cross-compiled controller, compares its messages,
// commands and statuses bit for bit with the host's, and writes per-call instruction counts,
// heap and stack high-water marks and the first mismatch to an output file.
//   qemu-system-arm -machine microbit ... -semihosting-config enable=on,target=native,arg=replay,arg=REC,arg=OUT
#include <malloc.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "semihosting.h"

namespace bristle::mcu {
/// This image's behavior: one robot's controller from resolved parameters (factory.cpp).
std::unique_ptr<Controller> MakeController(const ControllerContext& context, const Params& params);
}  // namespace bristle::mcu

extern "C" int FirmwareMain();

namespace {
using namespace bristle;
using namespace bristle::mcu;

// ---- heap: bytes live (malloc_usable_size) and their high-water mark, through operator new/delete.
std::size_t g_heapLive = 0;
std::size_t g_heapPeak = 0;
}  // namespace

void* operator new(std::size_t size) {
  void* pointer = std::malloc(size == 0 ? 1 : size);
  if (pointer == nullptr) {
    HostConsole("mcu: out of heap\n");
    HostExit(4);
  }
  g_heapLive += malloc_usable_size(pointer);
  if (g_heapLive > g_heapPeak) g_heapPeak = g_heapLive;
  return pointer;
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* pointer) noexcept {
  if (pointer == nullptr) return;
  g_heapLive -= malloc_usable_size(pointer);
  std::free(pointer);
}
void operator delete[](void* pointer) noexcept { operator delete(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { operator delete(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { operator delete(pointer); }

namespace {

// ---- instructions: nRF51 TIMER0, 32-bit at 16 MHz. Under `-icount shift=8` every instruction
// is 256 ns of virtual time, 4.096 timer ticks, so ticks * 125 / 512 rounded is the exact count.
volatile std::uint32_t& TimerRegister(std::uint32_t offset) {
  return *reinterpret_cast<volatile std::uint32_t*>(0x40008000U + offset);
}
void StartTimer() {
  TimerRegister(0x504) = 0;  // MODE: timer
  TimerRegister(0x508) = 3;  // BITMODE: 32 bit
  TimerRegister(0x510) = 0;  // PRESCALER: 16 MHz
  TimerRegister(0x000) = 1;  // TASKS_START
}
inline std::uint32_t Ticks() {
  TimerRegister(0x040) = 1;     // TASKS_CAPTURE[0]
  return TimerRegister(0x540);  // CC[0]
}
// Instructions of the measurement itself (the store and load of one Ticks() read), subtracted.
constexpr std::uint32_t kMeterInstructions = 3;
std::uint32_t Instructions(std::uint32_t begin, std::uint32_t end) {
  const std::uint64_t ticks = end - begin;
  const auto count = static_cast<std::uint32_t>((ticks * 125U + 256U) / 512U);
  return count > kMeterInstructions ? count - kMeterInstructions : 0;
}

// ---- stack: painted below the caller's frame before each robot, scanned after.
extern "C" std::uint32_t __stack_limit[];
constexpr std::uint32_t kPaint = 0xC0FFEE11U;
__attribute__((noinline)) std::uint32_t* StackPointer() {
  std::uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
__attribute__((noinline)) void PaintStack() {
  for (std::uint32_t* word = __stack_limit; word < StackPointer() - 16; ++word) *word = kPaint;
}
std::size_t StackUsedBelow(const std::uint32_t* top) {
  const std::uint32_t* word = __stack_limit;
  while (word < top && *word == kPaint) ++word;
  return static_cast<std::size_t>(reinterpret_cast<const char*>(top) - reinterpret_cast<const char*>(word));
}

// ---- output: text lines, buffered, written through semihosting.
int g_out = -1;
char g_outBuffer[1024];
std::size_t g_outUsed = 0;
void Flush() {
  if (g_outUsed > 0 && !HostWrite(g_out, g_outBuffer, g_outUsed)) {
    HostConsole("mcu: cannot write the output file\n");
    HostExit(2);
  }
  g_outUsed = 0;
}
void Put(std::string_view text) {
  for (const char c : text) {
    if (g_outUsed == sizeof(g_outBuffer)) Flush();
    g_outBuffer[g_outUsed++] = c;
  }
}
void PutNumber(std::uint64_t value) {
  char digits[24];
  int i = 0;
  do {
    digits[i++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (i > 0) Put(std::string_view(&digits[--i], 1));
}
void PutHex(const void* bytes, std::size_t size) {
  static constexpr char kHex[] = "0123456789abcdef";
  const auto* data = static_cast<const std::uint8_t*>(bytes);
  for (std::size_t i = 0; i < size; ++i) {
    Put(std::string_view(&kHex[data[i] >> 4], 1));
    Put(std::string_view(&kHex[data[i] & 15], 1));
  }
  if (size == 0) Put("-");
}

[[noreturn]] void Fail(const char* message) {
  HostConsole("mcu: ");
  HostConsole(message);
  HostConsole("\n");
  HostExit(2);
}

// ---- recording input.
int g_in = -1;
template <class T>
T Read() {
  T value;
  if (!HostRead(g_in, &value, sizeof(T))) Fail("recording ends early");
  return value;
}
std::string ReadText(std::size_t length) {
  std::string text(length, '\0');
  if (length > 0 && !HostRead(g_in, text.data(), length)) Fail("recording ends early");
  return text;
}

// One round's block, parsed in place: pointers into the block buffer.
constexpr std::size_t kMaxRobots = 64;
constexpr std::size_t kMaxBeacons = 4;
alignas(8) std::uint8_t g_block[16384];

class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}
  template <class T>
  T Get() {
    if (m_at + sizeof(T) > m_size) Fail("a round block is shorter than its contents");
    T value;
    std::memcpy(&value, m_data + m_at, sizeof(T));
    m_at += sizeof(T);
    return value;
  }
  const std::uint8_t* Bytes(std::size_t count) {
    if (m_at + count > m_size) Fail("a round block is shorter than its contents");
    const std::uint8_t* start = m_data + m_at;
    m_at += count;
    return start;
  }

 private:
  const std::uint8_t* m_data;
  std::size_t m_size;
  std::size_t m_at = 0;
};

// The recorded senses of one robot and round, answered by table lookups (a robot's driver
// would answer from its ranging and radio buffers the same way).
class ReplayPerception final : public Perception {
 public:
  Uid self = 0;
  std::int64_t round = 0;
  int robots = 0;
  std::size_t readable = 0;
  Uid readableUid[kMaxRobots] = {};
  bool has[kMaxRobots + 1] = {};
  double distance[kMaxRobots + 1] = {};
  std::size_t beacons = 0;
  std::string_view beaconName[kMaxBeacons];
  bool beaconHas[kMaxBeacons] = {};
  double beaconDistance[kMaxBeacons] = {};
  std::size_t inboxSize = 0;
  Message inbox[kMaxRobots];
  bool deciding = false;

  Uid Self() const override { return self; }
  std::int64_t Round() const override { return round; }
  int RobotCount() const override { return robots; }
  std::size_t NeighborCount() const override { return readable; }
  Uid NeighborAt(std::size_t i) const override { return readableUid[i]; }
  std::optional<double> Distance(Uid target) const override {
    if (target == 0 || target > kMaxRobots || !has[target]) return std::nullopt;
    return distance[target];
  }
  std::optional<double> BeaconDistance(std::string_view name) const override {
    for (std::size_t i = 0; i < beacons; ++i) {
      if (beaconName[i] == name) return beaconHas[i] ? std::optional<double>(beaconDistance[i]) : std::nullopt;
    }
    g_unrecordedBeacon = true;
    return std::nullopt;
  }
  std::size_t InboxSize() const override { return deciding ? inboxSize : 0; }
  const Message& InboxAt(std::size_t i) const override { return inbox[i]; }
  InboxView Inbox() const override { return InboxView::Contiguous(inbox, InboxSize()); }

  static bool g_unrecordedBeacon;
};
bool ReplayPerception::g_unrecordedBeacon = false;

ReplayPerception g_senses;

struct Expected {
  bool hasMessage = false;
  std::uint8_t size = 0;
  const std::uint8_t* payload = nullptr;
  double speed = 0.0;
  double turn = 0.0;
  std::uint8_t status = 0;
};

Expected ParseBlock(Cursor& cursor) {
  ReplayPerception& s = g_senses;
  for (std::size_t i = 0; i < s.readable; ++i) s.has[s.readableUid[i]] = false;
  s.round = cursor.Get<std::int64_t>();
  s.readable = cursor.Get<std::uint32_t>();
  if (s.readable > kMaxRobots) Fail("more readable robots than the firmware holds (64)");
  for (std::size_t i = 0; i < s.readable; ++i) {
    const Uid uid = cursor.Get<std::uint32_t>();
    if (uid == 0 || uid > kMaxRobots) Fail("a readable robot's uid is out of range (1..64)");
    s.readableUid[i] = uid;
    s.has[uid] = cursor.Get<std::uint8_t>() != 0;
    s.distance[uid] = cursor.Get<double>();
  }
  s.beacons = cursor.Get<std::uint32_t>();
  if (s.beacons > kMaxBeacons) Fail("more beacons than the firmware holds (4)");
  for (std::size_t i = 0; i < s.beacons; ++i) {
    const std::uint8_t length = cursor.Get<std::uint8_t>();
    s.beaconName[i] = std::string_view(reinterpret_cast<const char*>(cursor.Bytes(length)), length);
    s.beaconHas[i] = cursor.Get<std::uint8_t>() != 0;
    s.beaconDistance[i] = cursor.Get<double>();
  }
  s.inboxSize = cursor.Get<std::uint32_t>();
  if (s.inboxSize > kMaxRobots) Fail("more messages than the firmware holds (64)");
  for (std::size_t i = 0; i < s.inboxSize; ++i) {
    Message& message = s.inbox[i];
    message.sender = cursor.Get<std::uint32_t>();
    message.size = cursor.Get<std::uint8_t>();
    if (message.size > kMaxPayloadBytes) Fail("a recorded message is longer than 64 bytes");
    std::memcpy(message.payload.data(), cursor.Bytes(message.size), message.size);
  }
  Expected expected;
  expected.hasMessage = cursor.Get<std::uint8_t>() != 0;
  expected.size = cursor.Get<std::uint8_t>();
  expected.payload = cursor.Bytes(expected.size);
  expected.speed = cursor.Get<double>();
  expected.turn = cursor.Get<double>();
  expected.status = cursor.Get<std::uint8_t>();
  return expected;
}

Params ReadHeader(ControllerContext& context, std::uint32_t& robots, std::uint32_t& rounds) {
  char magic[4];
  if (!HostRead(g_in, magic, 4) || std::memcmp(magic, "BRMC", 4) != 0) Fail("not a bristle recording (magic BRMC)");
  if (Read<std::uint32_t>() != 1) Fail("recording version is not 1");
  const std::string behavior = ReadText(Read<std::uint8_t>());
  if (behavior != BRISTLE_MCU_BEHAVIOR) Fail("the recording is of another behavior than this image's");
  context.robot_count = static_cast<int>(Read<std::uint32_t>());
  context.limits.diameter = Read<double>();
  context.limits.max_step = Read<double>();
  context.limits.max_turn = Read<double>();
  context.max_message_bytes = Read<std::uint32_t>();
  Params params;
  const std::uint32_t count = Read<std::uint32_t>();
  for (std::uint32_t i = 0; i < count; ++i) {
    std::string name = ReadText(Read<std::uint8_t>());
    switch (Read<std::uint8_t>()) {
      case 0:
        params.Set(std::move(name), Read<std::uint8_t>() != 0);
        break;
      case 1:
        params.Set(std::move(name), Read<std::int64_t>());
        break;
      case 2:
        params.Set(std::move(name), Read<double>());
        break;
      case 3:
        params.Set(std::move(name), ReadText(Read<std::uint16_t>()));
        break;
      case 4: {
        ParamTable table(Read<std::uint32_t>());
        for (auto& row : table) {
          row.resize(Read<std::uint32_t>());
          for (double& cell : row) cell = Read<double>();
        }
        params.Set(std::move(name), std::move(table));
        break;
      }
      default:
        Fail("unknown parameter type in the recording header");
    }
  }
  robots = Read<std::uint32_t>();
  rounds = Read<std::uint32_t>();
  return params;
}

struct Mismatch {
  std::uint64_t count = 0;
};
Mismatch g_mismatch;

void Report(Uid uid, std::int64_t round, const char* field, const void* host, std::size_t hostSize, const void* mcu,
            std::size_t mcuSize) {
  if (g_mismatch.count++ > 0) return;  // the first one is written; the rest are counted
  Put("mismatch ");
  PutNumber(uid);
  Put(" ");
  PutNumber(static_cast<std::uint64_t>(round));
  Put(" ");
  Put(field);
  Put(" host=");
  PutHex(host, hostSize);
  Put(" mcu=");
  PutHex(mcu, mcuSize);
  Put("\n");
}

}  // namespace

extern "C" int FirmwareMain() {
  char line[512];
  if (!HostCommandLine(line, sizeof(line)))
    Fail("no command line (use -semihosting-config ...,arg=replay,arg=REC,arg=OUT)");
  // "replay RECORDING OUT": split on spaces.
  char* words[3] = {};
  int count = 0;
  for (char* c = line; *c != '\0' && count < 3;) {
    while (*c == ' ') *c++ = '\0';
    if (*c == '\0') break;
    words[count++] = c;
    while (*c != '\0' && *c != ' ') ++c;
  }
  if (count < 3) Fail("usage: replay RECORDING OUT");
  g_in = HostOpen(words[1], 1);
  if (g_in < 0) Fail("cannot open the recording");
  g_out = HostOpen(words[2], 5);
  if (g_out < 0) Fail("cannot open the output file");
  StartTimer();
  const std::size_t heapAtStart = g_heapLive;

  ControllerContext context;
  std::uint32_t robots = 0;
  std::uint32_t rounds = 0;
  std::size_t setupPeak = 0;
  std::size_t heapPeak = 0;
  std::size_t stackPeak = 0;
  std::size_t stateAfterBuild = 0;
  {
    Params params = ReadHeader(context, robots, rounds);
    setupPeak = g_heapPeak;
    g_senses.robots = context.robot_count;
    Put("image " BRISTLE_MCU_BEHAVIOR "\n");
    for (std::uint32_t r = 0; r < robots; ++r) {
      context.uid = Read<std::uint32_t>();
      g_senses.self = context.uid;
      // The controller as the robot would hold it: the construction's own transient use of
      // Params (a parsed configuration a real robot keeps in flash) is not counted.
      const std::size_t before = g_heapLive;
      std::unique_ptr<Controller> controller = MakeController(context, params);
      g_heapPeak = g_heapLive;
      stateAfterBuild = std::max(stateAfterBuild, g_heapLive - before);
      PaintStack();
      const std::uint32_t* top = StackPointer();
      for (std::uint32_t k = 0; k < rounds; ++k) {
        const auto bytes = Read<std::uint32_t>();
        if (bytes > sizeof(g_block)) Fail("a round block is larger than the firmware's 16 KB buffer");
        if (!HostRead(g_in, g_block, bytes)) Fail("recording ends early");
        Cursor cursor(g_block, bytes);
        const Expected expected = ParseBlock(cursor);
        g_senses.deciding = false;
        const std::uint32_t c0 = Ticks();
        const std::optional<Message> message = controller->Communicate(g_senses);
        const std::uint32_t c1 = Ticks();
        g_senses.deciding = true;
        const std::uint32_t d0 = Ticks();
        const Decision decision = controller->Decide(g_senses);
        const std::uint32_t d1 = Ticks();
        Put("call ");
        PutNumber(context.uid);
        Put(" ");
        PutNumber(static_cast<std::uint64_t>(g_senses.round));
        Put(" ");
        PutNumber(Instructions(c0, c1));
        Put(" ");
        PutNumber(Instructions(d0, d1));
        Put("\n");
        const std::uint8_t hasMessage = message ? 1 : 0;
        const std::uint8_t hostHas = expected.hasMessage ? 1 : 0;
        if (hasMessage != hostHas) Report(context.uid, g_senses.round, "message_present", &hostHas, 1, &hasMessage, 1);
        if (message && expected.hasMessage &&
            (message->size != expected.size ||
             std::memcmp(message->payload.data(), expected.payload, expected.size) != 0)) {
          Report(context.uid, g_senses.round, "message", expected.payload, expected.size, message->payload.data(),
                 message->size);
        }
        if (std::memcmp(&decision.command.speed, &expected.speed, sizeof(double)) != 0) {
          Report(context.uid, g_senses.round, "speed", &expected.speed, 8, &decision.command.speed, 8);
        }
        if (std::memcmp(&decision.command.turn, &expected.turn, sizeof(double)) != 0) {
          Report(context.uid, g_senses.round, "turn", &expected.turn, 8, &decision.command.turn, 8);
        }
        const auto status = static_cast<std::uint8_t>(decision.status);
        if (status != expected.status) Report(context.uid, g_senses.round, "status", &expected.status, 1, &status, 1);
      }
      heapPeak = std::max(heapPeak, g_heapPeak - before);
      stackPeak = std::max(stackPeak, StackUsedBelow(top));
      controller.reset();
    }
  }
  if (ReplayPerception::g_unrecordedBeacon) Put("note a beacon the host run never asked for was asked\n");
  Put("summary robots ");
  PutNumber(robots);
  Put(" rounds ");
  PutNumber(rounds);
  Put(" mismatches ");
  PutNumber(g_mismatch.count);
  Put(" heap_runtime ");
  PutNumber(heapAtStart);
  Put(" heap_setup_peak ");
  PutNumber(setupPeak);
  Put(" heap_state ");
  PutNumber(stateAfterBuild);
  Put(" heap_peak ");
  PutNumber(heapPeak);
  Put(" stack_peak ");
  PutNumber(stackPeak);
  Put("\n");
  Flush();
  HostClose(g_out);
  HostClose(g_in);
  return g_mismatch.count == 0 ? 0 : 1;
}
