#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rt {

// The whole of a text file the program reads (a scene, a mesh), refusing what is not a regular
// file (a directory, a FIFO: opened without waiting for a writer) and anything over 4 GiB
// before a byte is read. Throws InputError "cannot open|read <what> 'path': why".
std::string readTextFile(const std::string& path, const char* what);

// The same file mapped into memory instead of copied (a scene of a million spheres is 85 MB:
// copying it took longer than reading its spheres on two threads), with the same refusals and
// errors. The mapping is private and read-only; the text is valid while the object lives. (A
// file truncated by another process while it is mapped would fault: a scene is not written
// while it is rendered.)
class MappedTextFile {
public:
    MappedTextFile(const std::string& path, const char* what);
    ~MappedTextFile();
    MappedTextFile(const MappedTextFile&) = delete;
    MappedTextFile& operator=(const MappedTextFile&) = delete;

    std::string_view text() const { return {m_data, m_size}; }

private:
    const char* m_data = nullptr;
    size_t m_size = 0;
};

}  // namespace rt
