// SPDX-License-Identifier: MIT
// ARM semihosting (BKPT 0xAB) as QEMU implements it: files on the host, the command line, exit.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bristle::mcu {

/// Opens a host file ("rb" = mode 1, "wb" = mode 5); a handle, or -1.
int HostOpen(const char* path, int mode);
/// Reads exactly `bytes` into `buffer`; false when the file ends first.
bool HostRead(int handle, void* buffer, std::size_t bytes);
/// Writes `bytes` from `buffer`; false on failure.
bool HostWrite(int handle, const void* buffer, std::size_t bytes);
/// Closes a handle.
void HostClose(int handle);
/// Writes a NUL-terminated text to the host's console (stderr of qemu).
void HostConsole(const char* text);
/// The command line given by -semihosting-config arg=...; false when there is none.
bool HostCommandLine(char* buffer, std::size_t capacity);
/// Ends the emulation with exit status `code` (SYS_EXIT_EXTENDED).
[[noreturn]] void HostExit(int code);

}  // namespace bristle::mcu
