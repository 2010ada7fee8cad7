#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace rt {

// The whole of a text file the program reads (a scene, a mesh), refusing what is not a regular
// file (a directory, a FIFO: opened without waiting for a writer) and anything over 4 GiB
// before a byte is read. Throws InputError "cannot open|read <what> 'path': why".
std::string readTextFile(const std::string& path, const char* what);

// The same file mapped into memory instead of copied (a scene of a million spheres is 85 MB:
// copying it cost a third of the parse), with the same refusals and errors. The mapping is
// private and read-only; the text is valid while the object lives. A file truncated by another
// process while it is mapped would make reading its lost pages fault (SIGBUS): while one
// mapping is alive, such a fault in it gives the page zeros instead, and checkUnchanged then
// throws InputError "cannot read <what> 'path': it was truncated while it was read".
// A file under kCopiedBelow bytes is read into memory instead (a course scene): nothing is
// mapped, and a truncation after the read leaves its text whole.
class MappedTextFile {
public:
    static constexpr size_t kCopiedBelow = size_t{64} << 10;

    MappedTextFile(const std::string& path, const char* what);
    ~MappedTextFile();
    MappedTextFile(const MappedTextFile&) = delete;
    MappedTextFile& operator=(const MappedTextFile&) = delete;

    std::string_view text() const { return {m_data, m_size}; }
    // Throws if a page of the text was lost to a truncation (then the text read had zeros).
    void checkUnchanged() const;
    // Whether a truncation of the file cannot make reading the text crash: it was copied, is
    // empty, or is the guarded mapping (false while another mapping holds the guard).
    bool truncationSafe() const { return m_copy != nullptr || m_data == nullptr || m_guarded; }

private:
    std::string m_named;  // "<what> 'path'", for the error
    std::unique_ptr<char[]> m_copy;  // a small file's text (then nothing is mapped)
    const char* m_data = nullptr;
    size_t m_size = 0;
    bool m_guarded = false;  // this is the mapping whose faults the handler answers
};

}  // namespace rt
