// Limits checked before anything big is read or allocated: files must be regular files
// of a sane size, and allocations must fit in the machine's memory, so that a hostile or
// mistaken input gets an error naming the size rather than a hang or an out-of-memory kill.
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace musa {

/// Physical memory of this machine in bytes (8 GiB if it cannot be found).
uint64_t physicalMemoryBytes();

/// Throws std::runtime_error "<what> needs N MiB, more than the M MiB this machine can
/// spare" when `bytes` exceeds the memory limit (half the physical memory by default).
void checkMemory(uint64_t bytes, const std::string &what);

/// Sets the limit checkMemory() uses (0 restores the default), e.g. for an embedding
/// program with its own budget, or the fuzz targets.
void setMemoryLimit(uint64_t bytes);

/// Why a file could not be read; the message does not repeat the path.
struct FileError : std::runtime_error {
    enum Kind { NotFound, Directory, NotRegular, Other };
    FileError(Kind k, const std::string &what) : std::runtime_error(what), kind(k) {}
    Kind kind;
};

/// Throws FileError ("file not found", "is a directory, not a file", "is not a regular
/// file") unless `path` names a regular file.
void checkRegularFile(const std::string &path);

/// Reads a whole regular file (not a directory, device or pipe) of at most `maxBytes`.
/// Throws FileError.
std::string readFileBytes(const std::string &path, uint64_t maxBytes = uint64_t(1) << 32);

/// Calls `write` with a temporary path beside `path` (same folder and extension, so the
/// rename is atomic and writers that go by extension still work), then renames it over
/// `path`: an existing file is only ever replaced by a complete one. Creates missing
/// folders; removes the temporary file if `write` throws, and rethrows.
void writeAtomically(const std::string &path, const std::function<void(const std::string &tmp)> &write);

/// "1.5 GiB", "12 MiB", "640 KiB", "17 bytes".
std::string formatBytes(uint64_t bytes);

}  // namespace musa
