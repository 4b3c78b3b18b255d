#include "core/resources.h"
#include <unistd.h>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace musa {

uint64_t physicalMemoryBytes() {
    long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return uint64_t(8) << 30;
    return uint64_t(pages) * uint64_t(pageSize);
}

std::string formatBytes(uint64_t bytes) {
    char buf[64];
    if (bytes >= (uint64_t(1) << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1 << 30));
    else if (bytes >= (1 << 20)) std::snprintf(buf, sizeof buf, "%.0f MiB", double(bytes) / double(1 << 20));
    else if (bytes >= (1 << 10)) std::snprintf(buf, sizeof buf, "%.0f KiB", double(bytes) / double(1 << 10));
    else std::snprintf(buf, sizeof buf, "%llu bytes", (unsigned long long)bytes);
    return buf;
}

namespace {
std::atomic<uint64_t> gMemoryLimit{0};
}

void setMemoryLimit(uint64_t bytes) { gMemoryLimit = bytes; }

void checkMemory(uint64_t bytes, const std::string &what) {
    uint64_t set = gMemoryLimit.load();
    uint64_t limit = set ? set : physicalMemoryBytes() / 2;
    if (bytes > limit)
        throw std::runtime_error(what + " needs " + formatBytes(bytes) + ", more than the " + formatBytes(limit) +
                                 (set ? " allowed" : " this machine can spare (half its memory)"));
}

void checkRegularFile(const std::string &path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) throw FileError(FileError::NotFound, "file not found");
    if (fs::is_directory(st)) throw FileError(FileError::Directory, "is a directory, not a file");
    if (!fs::is_regular_file(st)) throw FileError(FileError::NotRegular, "is not a regular file");
}

std::string readFileBytes(const std::string &path, uint64_t maxBytes) {
    checkRegularFile(path);
    std::error_code ec;
    uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw FileError(FileError::Other, "cannot read file size");
    if (size > maxBytes)
        throw FileError(FileError::Other, "file is " + formatBytes(size) + ", more than the " + formatBytes(maxBytes) + " allowed");
    checkMemory(size, "reading the file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(FileError::Other, "cannot open file");
    std::string data(size_t(size), '\0');
    in.read(data.data(), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) throw FileError(FileError::Other, "cannot read file");
    return data;
}

void writeAtomically(const std::string &path, const std::function<void(const std::string &tmp)> &write) {
    std::filesystem::path target(path);
    if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
    std::string name(".");
    name += target.stem().string();
    name += ".tmp";
    name += std::to_string(::getpid());
    name += target.extension().string();
    std::string tmp = (target.parent_path() / name).string();
    try {
        write(tmp);
        std::filesystem::rename(tmp, target);
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
}

}  // namespace musa
