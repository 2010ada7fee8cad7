#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "raytracer/output_target.h"

namespace rt {

// A file that appears under its name only when complete, and several such files that
// appear together or not at all.
//
// Where the file system allows it (ext4, xfs, btrfs, tmpfs, ...) the file is written
// unnamed (O_TMPFILE) in the target's directory, so nothing is left behind by any way the
// process can die, SIGKILL and the OOM killer included; commit() links it into place.
// Elsewhere it is a hidden temporary beside the target (".out.tga.XXXXXX"), which a
// catchable fatal signal removes (SIGKILL cannot be caught: then it stays).
// A symlink at the name is followed: its target is replaced and the link kept. A directory,
// named pipe, device or socket at the name is refused.
class OutputFile {
public:
    // Creates the file now, so an unwritable destination fails before any rendering.
    // suffix ends a named temporary's name (for an image library that picks the format by
    // the name's extension). Throws InputError.
    explicit OutputFile(std::string path, const std::string& suffix = "");
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    // The name the user gave.
    const std::string& path() const { return m_path; }
    const OutputTarget& target() const { return m_target; }
    // A name an external writer can open the file by (for an unnamed file, /proc/self/fd/N).
    const std::string& temporaryPath() const { return m_unnamed ? m_procPath : m_tempPath; }

    // Appends bytes; throws InputError on failure (a full disk, say).
    void write(const void* data, size_t size);
    // Writes bytes at offset, from any thread (pwrite), for a file written in pieces in any
    // order; not mixed with write(). The pieces must not overlap: the final size is checked
    // against the sum of all bytes written. Throws InputError on failure.
    void writeAt(const void* data, size_t size, uint64_t offset);
    // For a writer that writes temporaryPath() itself: its size is then not checked.
    void closeForExternalWriter();

    // Puts the file in place; throws InputError on failure.
    void commit() { commitTogether({this}); }
    // Puts every file in place, or none: when one fails, those already replaced get their
    // old contents back. Catchable signals wait until it is over. Throws InputError.
    static void commitTogether(const std::vector<OutputFile*>& files);

private:
    enum class Placed { Nothing, Linked, Exchanged, Renamed };

    void finishWriting();
    void place();
    void undo();
    void removeLeftovers();
    // A fresh hidden name beside the target, for a temporary or an old file.
    std::string hiddenName(const std::string& suffix) const;
    // write and writeAt: the loop both share (output_file.cpp).
    template <typename WriteSome>
    void writeAll(const void* data, size_t size, const WriteSome& writeSome);

    std::string m_path;
    OutputTarget m_target;
    std::string m_suffix;
    std::string m_tempPath;    // the named temporary, or (during a commit) the staged name
    std::string m_procPath;    // /proc/self/fd/N for an unnamed file
    std::string m_backupPath;  // the old file, kept until the commit is over
    int m_fd = -1;
    bool m_unnamed = false;
    bool m_external = false;
    bool m_committed = false;
    bool m_targetWasFile = false;
    Placed m_placed = Placed::Nothing;
    std::atomic<uint64_t> m_written{0};
    int m_slot = -1;  // in the signal handler's table
};

}  // namespace rt
