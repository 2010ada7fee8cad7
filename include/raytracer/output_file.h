#pragma once

#include <string>

namespace rt {

// A file that appears under its name only when complete. It is written to a temporary file
// beside the target (same directory, so the final rename is atomic) and renamed over the
// target by commit(). Until then the target, if it exists, is untouched; a failed or
// interrupted run removes the temporary (also on SIGINT, SIGTERM and SIGHUP).
class OutputFile {
public:
    // Creates the temporary now, so an unwritable destination fails before any rendering.
    // suffix ends the temporary's name (image libraries pick the format by extension).
    explicit OutputFile(std::string path, const std::string& suffix = "");
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    const std::string& path() const { return m_path; }
    const std::string& temporaryPath() const { return m_tempPath; }

    // Appends bytes; throws InputError on failure (a full disk, say).
    void write(const void* data, size_t size);
    // Flushes, closes and renames into place; throws InputError on failure.
    void commit();
    // Closes the descriptor for a writer that reopens the temporary by name.
    void closeForExternalWriter();

private:
    // Replaces an existing regular file by swapping names; false if that was not done.
    bool replaceByExchange();

    std::string m_path;
    std::string m_tempPath;
    int m_fd = -1;
    int m_slot = -1;  // in the signal handler's table
    bool m_committed = false;
};

}  // namespace rt
