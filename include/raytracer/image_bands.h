#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "raytracer/image.h"

namespace rt {

// Takes the finished rows of an 8-bit RGB image as they come (a TGA file written in place:
// tga_writer.h), so that the image is never held whole.
class RowSink {
public:
    virtual ~RowSink() = default;
    // Bytes the sink may fill just before the first row (a file's header), so that the first
    // rows and the header go out together.
    virtual size_t headerRoom() const { return 0; }
    // Whether its pixels come as B, G, R (a TGA's order: then no pass swaps them) instead of
    // R, G, B.
    virtual bool takesBgr() const { return false; }
    // Rows y0 .. y0 + rows - 1 (counted from the top), complete, one after another at pixels;
    // when y0 is 0, the headerRoom() bytes before pixels are the sink's to fill. Called once
    // for every row, from any thread, in any order. Throws on failure (InputError for a full
    // disk).
    virtual void takeRows(int y0, int rows, uint8_t* pixels) = 0;
};

// The rows of one 8-bit RGB image while the renderer fills them, band by band from any
// thread. Either the whole image, in memory; or, given a sink, chunks of whole rows: a chunk
// gets a buffer when its first band is handed out, goes to the sink when its last band is
// done, and its buffer then serves a later chunk. Bands are handed out in order, so only the
// chunks of the bands in flight live at once: at 4096x4096, a few buffers of 192 KiB where the
// whole image would take 48 MiB.
class ImageBands {
public:
    // Rows kept in image (which outlives this).
    explicit ImageBands(Image& image);
    // Rows streamed to sink (which outlives this), in chunks of whole bands of bandRows rows;
    // every band the renderer asks for starts at a multiple of bandRows.
    ImageBands(int width, int height, int bandRows, RowSink& sink);
    ~ImageBands();
    ImageBands(const ImageBands&) = delete;
    ImageBands& operator=(const ImageBands&) = delete;

    // The byte of a pixel its red goes to, 0 or 2 (the sink's order: RowSink::takesBgr); green
    // is always byte 1.
    int redByte() const { return m_sink && m_sink->takesBgr() ? 2 : 0; }
    // Where rows y0 .. y1 - 1 go: row y0's first byte; each next row 3 width bytes further.
    // y0 is a multiple of bandRows, y1 at most y0 + bandRows. Throws std::bad_alloc.
    uint8_t* band(int y0, int y1);
    // Rows y0 .. y1 - 1, written through band(y0, y1), are complete: a chunk they complete goes
    // to the sink, from this thread. Throws what the sink throws.
    void bandDone(int y0, int y1);

    // Rows per chunk for an image of this width: chunks of about 256 KiB, whole bands.
    static int chunkRowsFor(int width, int height, int bandRows);

private:
    struct Chunk {
        std::atomic<int> rowsLeft{0};
        uint8_t* buffer = nullptr;  // headerRoom bytes, then the rows
    };
    uint8_t* takeBuffer();  // a spare, or a new one; under m_buffersMutex
    Image* m_image = nullptr;
    RowSink* m_sink = nullptr;
    size_t m_rowBytes = 0;
    int m_height = 0;
    int m_chunkRows = 0;
    size_t m_headerRoom = 0;
    std::unique_ptr<Chunk[]> m_chunks;
    int m_chunkCount = 0;
    size_t m_bufferBytes = 0;
    std::mutex m_buffersMutex;  // for every chunk's buffer, and the spares
    std::vector<uint8_t*> m_spareBuffers;  // of chunks already sent
    int m_buffersMade = 0;
};

}  // namespace rt
