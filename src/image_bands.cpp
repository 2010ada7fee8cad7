#include "raytracer/image_bands.h"

#include <algorithm>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace rt {

namespace {

// A chunk's buffer, its pages mapped in by the one system call that allocates it: every byte
// of it is written, and a 200x200 image's two buffers otherwise take ~60 page faults, one per
// 4 KiB first touched (measured in a loop: 59 pages in 31 us populated against 47 us faulted).
uint8_t* allocateBuffer(size_t bytes) {
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return static_cast<uint8_t*>(p);
}

void releaseBuffer(uint8_t* buffer, size_t bytes) {
    if (buffer) ::munmap(buffer, bytes);
}

}  // namespace

int ImageBands::chunkRowsFor(int width, int height, int bandRows) {
    // About 256 KiB: few system calls (at 4096x4096, 256 writes of 192 KiB an image), and
    // buffers small enough that the workers' live ones stay in the caches. A small image is
    // one chunk: a 200x200 TGA goes out in one write, header and all.
    constexpr size_t kTargetBytes = 256u << 10;
    const size_t rowBytes = 3 * static_cast<size_t>(std::max(width, 1));
    const int bands = std::max<int>(1, static_cast<int>(kTargetBytes / rowBytes) / bandRows);
    const long long rows = static_cast<long long>(bands) * bandRows;
    return rows >= height ? height : static_cast<int>(rows);
}

ImageBands::ImageBands(Image& image) : m_image(&image), m_height(image.height()) {}

ImageBands::ImageBands(int width, int height, int bandRows, RowSink& sink)
    : m_sink(&sink), m_rowBytes(3 * static_cast<size_t>(width)), m_height(height),
      m_chunkRows(chunkRowsFor(width, height, bandRows)), m_headerRoom(sink.headerRoom()) {
    m_chunkCount = height > 0 ? (height + m_chunkRows - 1) / m_chunkRows : 0;
    m_chunks = std::make_unique<Chunk[]>(static_cast<size_t>(m_chunkCount));
    for (int c = 0; c < m_chunkCount; ++c)
        m_chunks[static_cast<size_t>(c)].rowsLeft.store(std::min(m_chunkRows, height - c * m_chunkRows));
    // Every buffer has room for a header, so that any can serve any chunk.
    m_bufferBytes = m_headerRoom + static_cast<size_t>(m_chunkRows) * m_rowBytes;
}

ImageBands::~ImageBands() {
    for (int c = 0; c < m_chunkCount; ++c) releaseBuffer(m_chunks[static_cast<size_t>(c)].buffer, m_bufferBytes);
    for (uint8_t* spare : m_spareBuffers) releaseBuffer(spare, m_bufferBytes);
}

uint8_t* ImageBands::takeBuffer() {
    if (!m_spareBuffers.empty()) {
        uint8_t* buffer = m_spareBuffers.back();
        m_spareBuffers.pop_back();
        return buffer;
    }
    // Room among the spares for every buffer there is, so that bandDone can always keep one.
    m_spareBuffers.reserve(static_cast<size_t>(m_buffersMade) + 1);
    uint8_t* buffer = allocateBuffer(m_bufferBytes);
    ++m_buffersMade;
    return buffer;
}

uint8_t* ImageBands::band(int y0, int /*y1*/) {
    if (m_image) return m_image->row(y0);
    const int c = y0 / m_chunkRows;
    Chunk& chunk = m_chunks[static_cast<size_t>(c)];
    uint8_t* buffer;
    {
        const std::lock_guard lock(m_buffersMutex);
        if (!chunk.buffer) chunk.buffer = takeBuffer();
        buffer = chunk.buffer;
    }
    return buffer + m_headerRoom + static_cast<size_t>(y0 - c * m_chunkRows) * m_rowBytes;
}

void ImageBands::bandDone(int y0, int y1) {
    if (m_image) return;
    const int c = y0 / m_chunkRows;
    Chunk& chunk = m_chunks[static_cast<size_t>(c)];
    // The last band of the chunk sees every other band's pixels (acquire), whichever thread
    // wrote them (release).
    if (chunk.rowsLeft.fetch_sub(y1 - y0, std::memory_order_acq_rel) != y1 - y0) return;
    uint8_t* buffer;
    {
        const std::lock_guard lock(m_buffersMutex);
        buffer = chunk.buffer;
        chunk.buffer = nullptr;
    }
    struct Keep {  // the buffer goes back to the spares even if the sink throws
        ImageBands& bands;
        uint8_t* buffer;
        ~Keep() {
            const std::lock_guard lock(bands.m_buffersMutex);
            bands.m_spareBuffers.push_back(buffer);  // never reallocates: takeBuffer reserved room
        }
    } keep{*this, buffer};
    const int first = c * m_chunkRows;
    m_sink->takeRows(first, std::min(m_chunkRows, m_height - first), buffer + m_headerRoom);
}

}  // namespace rt
