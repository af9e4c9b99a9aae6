// Atomic file writes: a reader (or a run killed half-way) never sees a half-written file.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace granjam::io {

/// Age after which a dead writer's temporary file of the same path is removed (seconds).
inline constexpr long kStaleTemporarySeconds = 600;

/// Writes a file so that `path` either keeps its previous content (or stays absent) or holds the
/// complete new content, never a part of it:
///   1. `writer` writes into a new temporary file in the directory of `path`, named
///      "<path>.tmp.<pid>.<counter>" and created exclusively (O_EXCL), so concurrent writers and
///      stale temporaries of an earlier run never collide;
///   2. the stream is flushed and the temporary file fsync'ed and closed;
///   3. it is renamed onto `path` (rename(2) replaces the name in one step);
///   4. the directory is fsync'ed, so the rename itself survives a crash (best effort: a file
///      system that cannot fsync a directory is not an error).
/// On any failure before the rename (cannot create the temporary file, a write error such as a
/// full disk, `writer` throwing) the temporary file is removed and `path` is untouched. Failures
/// of granjam's own steps throw std::runtime_error with a one-line message naming `path` and the
/// reason (strerror); an exception thrown by `writer` is propagated unchanged.
///
/// A run killed between steps 1 and 3 can leave a "<path>.tmp.*" file behind, but never a partial
/// file at `path`. The next successful write of `path` removes such leftovers: those whose
/// process no longer runs on this machine and that have not changed for kStaleTemporarySeconds
/// (10 minutes; a writer on another host of a shared file system keeps its file changing). Before
/// 2026-12-18 nothing removed them, and every killed leg of a long run left a checkpoint-sized
/// file (600 MB at N = 10^6). The new file gets the default permissions (0666 minus the umask), not those of
/// the file it replaces; a symbolic link at `path` is replaced by the file, not followed.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// The same guarantee for libraries that create their file by name (HDF5): `create` receives the
/// path of an empty temporary file in the same directory and writes the complete file there; it is
/// then fsynced and renamed onto `path`. If `create` throws, the temporary is removed.
void write_named_file_atomically(const std::string& path, const std::function<void(const std::string&)>& create);

}  // namespace granjam::io
