#pragma once

#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

#include "raytracer/sphere.h"

namespace rt {

// The spheres of a long run (sphere_run.h), built in place where they stay, in chunks of 2 MiB
// that never move: a million spheres are 28 chunks, where a deque makes 125,000 blocks of 512
// bytes (each with malloc's header). Each chunk is memory of its own from the system, asked to
// come in one 2 MiB page (transparent huge pages, "madvise" mode): its first touch is one page
// fault, not 512. Only what is touched is resident.
class SphereStore {
    struct Chunk {
        Sphere* spheres;
        size_t size;  // built, at most kPerChunk
    };

public:
    SphereStore() = default;
    SphereStore(SphereStore&& other) noexcept : m_chunks(std::move(other.m_chunks)), m_size(other.m_size) {
        other.m_chunks.clear();
        other.m_size = 0;
    }
    SphereStore& operator=(SphereStore&& other) noexcept {
        if (this != &other) {
            clear();
            m_chunks = std::move(other.m_chunks);
            m_size = other.m_size;
            other.m_chunks.clear();
            other.m_size = 0;
        }
        return *this;
    }
    SphereStore(const SphereStore&) = delete;
    SphereStore& operator=(const SphereStore&) = delete;
    ~SphereStore() { clear(); }

    // A sphere built at the end; it never moves.
    template <typename... Args>
    Sphere& emplace_back(Args&&... args) {
        if (m_chunks.empty() || m_chunks.back().size == kPerChunk) addChunk();
        Chunk& chunk = m_chunks.back();
        Sphere* sphere = new (chunk.spheres + chunk.size) Sphere(std::forward<Args>(args)...);
        ++chunk.size;
        ++m_size;
        return *sphere;
    }

    size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }
    // Destroys every sphere and gives back the memory.
    void clear();

    // Sphere i of the order built (i < size()).
    Sphere& operator[](size_t i) { return m_chunks[i / kPerChunk].spheres[i % kPerChunk]; }
    const Sphere& operator[](size_t i) const { return m_chunks[i / kPerChunk].spheres[i % kPerChunk]; }

    // In the order built.
    template <typename Value>
    class Iterator {
    public:
        using iterator_category = std::forward_iterator_tag;
        using value_type = Sphere;
        using difference_type = std::ptrdiff_t;
        using pointer = Value*;
        using reference = Value&;
        Iterator() = default;
        Iterator(const std::vector<Chunk>* chunks, size_t chunk, size_t at)
            : m_chunks(chunks), m_chunk(chunk), m_at(at) {}
        reference operator*() const { return (*m_chunks)[m_chunk].spheres[m_at]; }
        pointer operator->() const { return &**this; }
        Iterator& operator++() {
            if (++m_at == (*m_chunks)[m_chunk].size) {
                ++m_chunk;
                m_at = 0;
            }
            return *this;
        }
        Iterator operator++(int) {
            Iterator before = *this;
            ++*this;
            return before;
        }
        bool operator==(const Iterator& o) const { return m_chunk == o.m_chunk && m_at == o.m_at; }

    private:
        const std::vector<Chunk>* m_chunks = nullptr;
        size_t m_chunk = 0, m_at = 0;
    };
    using iterator = Iterator<Sphere>;
    using const_iterator = Iterator<const Sphere>;
    iterator begin() { return {&m_chunks, 0, 0}; }
    iterator end() { return {&m_chunks, m_chunks.size(), 0}; }
    const_iterator begin() const { return {&m_chunks, 0, 0}; }
    const_iterator end() const { return {&m_chunks, m_chunks.size(), 0}; }

    static constexpr size_t kChunkBytes = size_t{2} << 20;
    static constexpr size_t kPerChunk = kChunkBytes / sizeof(Sphere);

private:
    // One more chunk, empty; std::bad_alloc if the system gives no memory.
    void addChunk();

    std::vector<Chunk> m_chunks;  // none empty but maybe the last
    size_t m_size = 0;
};

}  // namespace rt
