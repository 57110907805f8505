// program_cache.hpp (internal): compiled programs kept between processes.
//
// A program built from source is kept as the driver's own binary
// (clGetProgramInfo(CL_PROGRAM_BINARIES)) in the cache folder: $CLSHADE_CACHE_DIR, else
// $XDG_CACHE_HOME/clshade, else ~/.cache/clshade; CLSHADE_CACHE_DIR set but empty turns
// the cache off, and so do kernels read from CLSHADE_KERNEL_DIR. An entry is named by a 128-bit hash of its identity
// (platform, device, driver and device versions, build options, the kernel source) and holds the identity itself, the
// binary's length and a checksum over both, so a colliding, truncated, damaged or foreign file is a miss, never a
// wrong program. Entries are written whole or not at all (a temporary renamed into place), so concurrent processes
// may fill one folder; the last writer wins with an equal entry. A binary the driver refuses, or one that holds
// another variant than its identity says (program.cpp checks the variant's kernel name), is rebuilt from source.
//
// A binary is native code the process runs, and a checksum keeps out damage, not a
// writer: so the folder is used only if it is this user's own and no one else may
// write to it (as ssh treats ~/.ssh), and each entry only if it is this user's and
// writable by no one else; the folder is made 0700 and the entries 0600.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cl/cl.hpp"

namespace clshade {

// Where one program's binary is kept.
struct ProgramCacheEntry {
    std::string path;      // empty: the cache is off
    std::string identity;  // what the binary was built from, one line per field
};

// The cache folder ("" when off).
std::string program_cache_dir();
// Why the cache folder may not be used ("" when it may, or when it does not exist yet):
// not a folder, another user's, or writable by others.
std::string program_cache_refusal(const std::string& dir);

// The entry for `source` built with `options` for `device`.
ProgramCacheEntry program_cache_entry(const cl::Device& device, const std::string& source, const std::string& options);

// The binary kept for `entry`, if there is a sound one.
std::optional<std::vector<unsigned char>> load_program_binary(const ProgramCacheEntry& entry);

// The bytes of an entry file holding `binary`.
std::vector<unsigned char> program_cache_file(const ProgramCacheEntry& entry, const std::vector<unsigned char>& binary);

// Keep `program`'s binary for `entry`. A failure to write is not an error (the next
// process builds from source again); returns whether the entry was written.
bool store_program_binary(const ProgramCacheEntry& entry, const cl::Program& program);

}  // namespace clshade
