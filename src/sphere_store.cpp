#include "raytracer/sphere_store.h"

#include <new>
#include <sys/mman.h>

namespace rt {

void SphereStore::addChunk() {
    m_chunks.reserve(m_chunks.size() + 1);  // first, so that nothing is lost if it throws
    // Anonymous memory of its own: zeros, untouched until a sphere is built there. Aligned to
    // 2 MiB by the system (as a mapping of that size is, where huge pages are enabled), so the
    // advice can give it one huge page; the advice is only that.
    void* memory = ::mmap(nullptr, kChunkBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (memory == MAP_FAILED) throw std::bad_alloc();
    ::madvise(memory, kChunkBytes, MADV_HUGEPAGE);
    m_chunks.push_back({static_cast<Sphere*>(memory), 0});
}

void SphereStore::clear() {
    for (const Chunk& chunk : m_chunks) {
        for (size_t i = 0; i < chunk.size; ++i) chunk.spheres[i].~Sphere();
        ::munmap(chunk.spheres, kChunkBytes);
    }
    m_chunks.clear();
    m_size = 0;
}

}  // namespace rt
