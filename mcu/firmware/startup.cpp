// SPDX-License-Identifier: MIT
// Reset handler and vector table for the emulated Cortex-M0: copies .data, clears .bss, runs the
// static constructors, calls main and exits through semihosting with its status.
#include <cstdint>
#include <cstring>

#include "semihosting.h"

extern "C" {
extern std::uint32_t __tls_load[], __tdata_start[], __tdata_end[], __tbss_start[], __tbss_end[];
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __stack_top[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int FirmwareMain();
[[noreturn]] void ResetHandler();
[[noreturn]] void FaultHandler();
}

extern "C" void ResetHandler() {
  std::memcpy(__data_start, __data_load,
              static_cast<std::size_t>(reinterpret_cast<char*>(__data_end) - reinterpret_cast<char*>(__data_start)));
  std::memset(__bss_start, 0,
              static_cast<std::size_t>(reinterpret_cast<char*>(__bss_end) - reinterpret_cast<char*>(__bss_start)));
  std::memcpy(__tdata_start, __tls_load,
              static_cast<std::size_t>(reinterpret_cast<char*>(__tdata_end) - reinterpret_cast<char*>(__tdata_start)));
  std::memset(__tbss_start, 0,
              static_cast<std::size_t>(reinterpret_cast<char*>(__tbss_end) - reinterpret_cast<char*>(__tbss_start)));
  for (auto* init = __preinit_array_start; init != __preinit_array_end; ++init) (*init)();
  for (auto* init = __init_array_start; init != __init_array_end; ++init) (*init)();
  bristle::mcu::HostExit(FirmwareMain());
}

// A hard fault (for example an instruction ARMv6-M does not have) ends the run with status 3.
extern "C" void FaultHandler() {
  bristle::mcu::HostConsole("mcu: hard fault\n");
  bristle::mcu::HostExit(3);
}

// Initial stack pointer, reset, NMI, hard fault.
__attribute__((section(".vectors"), used)) const void* const kVectors[4] = {
    __stack_top, reinterpret_cast<const void*>(&ResetHandler), reinterpret_cast<const void*>(&FaultHandler),
    reinterpret_cast<const void*>(&FaultHandler)};

// newlib-nano's malloc grows the heap through _sbrk: within [__heap_start, __heap_end) only.
extern "C" {
extern char __heap_start[], __heap_end[];
char* g_heapBreak = __heap_start;
void* _sbrk(std::ptrdiff_t increment) {
  if (g_heapBreak + increment > __heap_end) return reinterpret_cast<void*>(-1);
  char* previous = g_heapBreak;
  g_heapBreak += increment;
  return previous;
}
}

// The few system calls newlib and libstdc++ reach (abort, static destructors): no OS here.
extern "C" {
void* __dso_handle = nullptr;
[[noreturn]] void _exit(int code) { bristle::mcu::HostExit(code); }
int _kill(int pid, int signal) {
  (void)pid;
  bristle::mcu::HostExit(128 + signal);
}
int _getpid() { return 1; }
}

// The thread pointer of the only thread: ARM's TLS variant 1 puts the block 8 bytes after it.
// __aeabi_read_tp may change r0 only.
__asm__(
    "  .syntax unified\n"
    "  .section .text.__aeabi_read_tp,\"ax\",%progbits\n"
    "  .global __aeabi_read_tp\n"
    "  .type __aeabi_read_tp, %function\n"
    "  .thumb_func\n"
    "__aeabi_read_tp:\n"
    "  ldr r0, =__tdata_start - 8\n"
    "  bx lr\n"
    "  .pool\n");
