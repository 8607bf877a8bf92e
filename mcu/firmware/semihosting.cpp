// SPDX-License-Identifier: MIT
#include "semihosting.h"

#include <cstring>

namespace bristle::mcu {
namespace {
constexpr int kSysOpen = 0x01, kSysClose = 0x02, kSysWrite0 = 0x04, kSysWrite = 0x05, kSysRead = 0x06,
              kSysGetCmdline = 0x15, kSysExitExtended = 0x20;
constexpr std::uint32_t kApplicationExit = 0x20026;

int Call(int operation, const void* argument) {
  register int r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace

int HostOpen(const char* path, int mode) {
  const std::uint32_t block[3] = {reinterpret_cast<std::uint32_t>(path), static_cast<std::uint32_t>(mode),
                                  static_cast<std::uint32_t>(std::strlen(path))};
  return Call(kSysOpen, block);
}

bool HostRead(int handle, void* buffer, std::size_t bytes) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), reinterpret_cast<std::uint32_t>(buffer), bytes};
  return Call(kSysRead, block) == 0;  // the number of bytes NOT read
}

bool HostWrite(int handle, const void* buffer, std::size_t bytes) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), reinterpret_cast<std::uint32_t>(buffer), bytes};
  return Call(kSysWrite, block) == 0;
}

void HostClose(int handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  Call(kSysClose, block);
}

void HostConsole(const char* text) { Call(kSysWrite0, text); }

bool HostCommandLine(char* buffer, std::size_t capacity) {
  std::uint32_t block[2] = {reinterpret_cast<std::uint32_t>(buffer), capacity};
  return Call(kSysGetCmdline, block) == 0;
}

void HostExit(int code) {
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(code)};
  Call(kSysExitExtended, block);
  for (;;) {
  }
}

}  // namespace bristle::mcu
