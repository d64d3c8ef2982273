#pragma once
// Files that survive a crash whole or not at all, and checksums to tell a damaged one.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace stinr {

// CRC-32 (zlib's, the polynomial of gzip and PNG) of `n` bytes; `prev`, the CRC of the bytes
// before them, continues it (0: none).
uint32_t crc32_of(const void* data, size_t n, uint32_t prev = 0);
inline uint32_t crc32_of(const std::string& s) { return crc32_of(s.data(), s.size()); }
// A CRC-32 as stinr writes it in its files: 8 lowercase hex digits.
std::string crc32_hex(uint32_t crc);

// The name of `path`'s temporary in this process (PATH.part-PID, create_temporary's); and a
// refusal (BadInput, `what` naming the output) when something is already there, made before
// the work rather than at the write.
std::string temporary_name(const std::string& path);
void check_temporary_free(const std::string& path, const std::string& what);

// Writes `bytes` to `path` in one step: into PATH.part-PID (create_temporary), flushed to the disk (fsync), renamed
// over `path`, and the folder's entry flushed too; so after a crash or power cut `path` holds the
// old bytes or the new ones, never a mix. BadInput naming `path` on any failure (the temporary
// file removed). An existing `path` must be a regular file.
void write_file_durably(const std::string& path, const std::string& bytes);

// Creates `path`'s temporary, PATH.part-PID, empty and for writing only, exclusively: never
// over a file that is already there and never through a symbolic link (O_CREAT | O_EXCL |
// O_NOFOLLOW), so a link or a file a user put at that name is left as it is. Returns the open
// descriptor and sets `tmp`; BadInput naming `path` and the temporary when it cannot.
int create_temporary(const std::string& path, std::string& tmp);
// The same as a stdio stream for writing (binary); BadInput naming `path` when it cannot, with
// nothing left behind.
FILE* open_temporary(const std::string& path, std::string& tmp);

// Whether the process `pid` is alive (a temporary file named after a dead one is stale).
bool process_alive(long pid);
// Whether `name` is `prefix` followed by the decimal PID of a process that is no longer alive:
// a temporary (PATH.part-PID, OUT.stinr-new-PID) that a killed run left behind.
bool left_by_dead_process(const std::string& name, const std::string& prefix);
// Whether `name` (a file name or a relative path) is a temporary write_file_durably left
// behind: `stem`.part-PID with PID gone, or any NAME.part-PID when `stem` is empty.
bool dead_temporary(const std::string& name, const std::string& stem = "");

}  // namespace stinr
