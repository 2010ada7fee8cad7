#pragma once

#include <string>
#include <sys/types.h>

namespace rt {

// Where an output name really leads: a symlink is followed to the file it names (which is
// then replaced, the link kept), and the directory is identified by device and inode, so
// two spellings of one file ("a.tga", "./a.tga", "sub/../a.tga", an absolute path) compare
// equal whether or not the file exists yet.
struct OutputTarget {
    std::string directory;  // the directory the file is (or will be) in, as a path
    std::string name;       // its name in that directory
    bool exists = false;    // a regular file is there now
    dev_t directoryDevice = 0;
    ino_t directoryInode = 0;

    std::string path() const { return directory + "/" + name; }
    bool operator==(const OutputTarget& other) const {
        return directoryDevice == other.directoryDevice && directoryInode == other.directoryInode &&
               name == other.name;
    }
};

// Follows symlinks from path and checks what is there: nothing (the file will be created),
// a regular file (it will be replaced), or something an image must not replace (a
// directory, a named pipe, a device, a socket). Throws InputError ("cannot write 'path': ...")
// naming the user's spelling.
OutputTarget resolveOutputTarget(const std::string& path);

}  // namespace rt
