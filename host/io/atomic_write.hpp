// atomic_write.hpp (internal): output files that appear whole or not at all.
//
// A file is first written in full to a temporary beside its target, flushed to disk
// (fsync) and closed, every result checked; only then is it renamed to its final name
// and the folder flushed. So a final name never holds a truncated file, whatever fails
// (a full disk, a crash, a kill), and a resumed batch can trust every file it finds.
//
// Temporaries are named ".clshade-tmp-<host>-<pidns>-<pid>-<token>.<final name>": the
// writer's host name, PID namespace and process id, and 16 random hex digits, so a
// temporary cannot be mistaken for a user's file, nor one writer's for another's.
#pragma once

#include <string>
#include <vector>

namespace clshade {

// A file to write: its final path and its whole contents.
struct FileBytes {
    std::string path;
    const std::vector<unsigned char>* bytes = nullptr;
    unsigned mode = 0666;  // the new file's permissions, less the umask
};

// Write every file, all or none: all temporaries are written and flushed before the
// first rename; if any step fails, the temporaries and the files renamed so far are
// removed and Error names the file and the failing call with the system's reason.
void write_files_atomically(const std::vector<FileBytes>& files);

// A temporary not touched for this long is dead whoever wrote it (writers keep a
// temporary for the seconds it takes to write one file).
constexpr double kStaleTemporarySeconds = 24.0 * 3600.0;

// Remove, in `dir`, the temporaries of writers that are provably dead: written on this
// host in this PID namespace by a process that no longer runs, or older than
// kStaleTemporarySeconds. Nothing else is touched. Returns how many were removed.
size_t remove_stale_temporaries(const std::string& dir);

// Is `filename` (no folder) the name of one of clshade's temporaries?
bool is_temporary_name(const std::string& filename);

}  // namespace clshade
