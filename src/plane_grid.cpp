#include "raytracer/plane_grid.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <span>

#include <glm/geometric.hpp>

#include "raytracer/bounding_box.h"
#include "raytracer/depth_origin.h"
#include "raytracer/nearest_first.h"
#include "raytracer/object3d.h"
#include "raytracer/parallel_parts.h"
#include "raytracer/release_memory.h"
#include "raytracer/robust.h"
#include "raytracer/sphere.h"
#include "raytracer/triangle.h"
#include "raytracer/triangle_in_plane.h"

namespace rt {

namespace {

// floor(x) clamped to 0..n-1, for any x (a plain cast is undefined beyond int's range).
int cellIndex(double x, int n) {
    if (!(x >= 0)) return 0;
    if (x >= n - 1) return n - 1;
    return static_cast<int>(x);
}

// nu x nv cells of side cell (1 to 4096 each way) from (u0, v0), over width x height.
void setLayout(PlaneGrid& grid, double width, double height, double cell) {
    grid.nu = std::max(cellIndex(std::ceil(width / cell), 4097), 1);  // NaN-safe
    grid.nv = std::max(cellIndex(std::ceil(height / cell), 4097), 1);
    grid.nuLimit = grid.nu;
    grid.nvLimit = grid.nv;
    grid.invCell = 1.0 / cell;
}

// The cells a disc is listed in: those its bounding square touches, [iu0, iu1] x [iv0, iv1].
struct CellRange {
    int iu0, iu1, iv0, iv1;
};

CellRange cellRange(const PlaneGrid& grid, const PlaneGrid::Entry& e) {
    const double reach = squareRoot(double{e.reach2}) * (1 + 4 * kUnitRoundoff);
    return {cellIndex((e.u - reach - grid.u0) * grid.invCell, grid.nu),
            cellIndex((e.u + reach - grid.u0) * grid.invCell, grid.nu),
            cellIndex((e.v - reach - grid.v0) * grid.invCell, grid.nv),
            cellIndex((e.v + reach - grid.v0) * grid.invCell, grid.nv)};
}

// The cell a disc's centre lies in (clamped to the grid).
size_t centreCell(const PlaneGrid& grid, const PlaneGrid::Entry& e) {
    return static_cast<size_t>(cellIndex((e.v - grid.v0) * grid.invCell, grid.nv)) * static_cast<size_t>(grid.nu) +
           static_cast<size_t>(cellIndex((e.u - grid.u0) * grid.invCell, grid.nu));
}

// The rows and the cells that all discs' ranges span together.
struct Spans {
    double rows = 0, cells = 0;
};

// The entries in runs, one a part (the parts' own vectors as they were placed, or one vector
// split), so that a pass over them all takes one thread a run.
using EntryRuns = std::vector<std::span<const PlaneGrid::Entry>>;

EntryRuns runsOf(const std::vector<PlaneGrid::Entry>& entries) {
    const int parts = preparationParts(entries.size());
    EntryRuns runs;
    for (int part = 0; part < parts; ++part)
        runs.emplace_back(entries.data() + partBegin(entries.size(), parts, part),
                          partBegin(entries.size(), parts, part + 1) - partBegin(entries.size(), parts, part));
    return runs;
}

size_t countOf(const EntryRuns& runs) {
    size_t n = 0;
    for (const auto& run : runs) n += run.size();
    return n;
}

// Calls f(run index, run) for every run, each on a thread of its own (but the first); a
// small scene's one run on this thread.
template <typename F>
void eachRun(const EntryRuns& runs, const F& f) {
    runParts(static_cast<int>(runs.size()), [&](int r) { f(static_cast<size_t>(r), runs[static_cast<size_t>(r)]); });
}

Spans spans(const PlaneGrid& grid, const EntryRuns& runs) {
    // (Sums of whole numbers, exact in double: in any order the same.)
    std::vector<Spans> partial(runs.size());
    eachRun(runs, [&](size_t r, std::span<const PlaneGrid::Entry> run) {
        Spans total;
        for (const auto& e : run) {
            const CellRange range = cellRange(grid, e);
            total.rows += range.iv1 - range.iv0 + 1;
            total.cells += double(range.iu1 - range.iu0 + 1) * double(range.iv1 - range.iv0 + 1);
        }
        partial[r] = total;
    });
    Spans total;
    for (const Spans& p : partial) {
        total.rows += p.rows;
        total.cells += p.cells;
    }
    return total;
}

// The grid's cells over the part of the plane the rays cover that the entries reach: about
// two a disc, at least 32 x 32, at most 4096 x 4096; one cell for all (invCell 0 puts every
// ray in it) where the discs span no area. Returns what the discs span together.
Spans layOut(PlaneGrid& grid, const EntryRuns& runs, double view) {
    // (Minima and maxima: in any order the same.)
    struct Box {
        double uMin, uMax, vMin, vMax;
    };
    std::vector<Box> boxes(runs.size(), Box{view, -view, view, -view});
    eachRun(runs, [&](size_t r, std::span<const PlaneGrid::Entry> run) {
        Box box = boxes[r];
        for (const auto& e : run) {
            const double reach = squareRoot(double{e.reach2});
            box.uMin = std::min(box.uMin, e.u - reach);
            box.uMax = std::max(box.uMax, e.u + reach);
            box.vMin = std::min(box.vMin, e.v - reach);
            box.vMax = std::max(box.vMax, e.v + reach);
        }
        boxes[r] = box;
    });
    double uMin = view, uMax = -view, vMin = view, vMax = -view;
    for (const Box& box : boxes) {
        uMin = std::min(uMin, box.uMin);
        uMax = std::max(uMax, box.uMax);
        vMin = std::min(vMin, box.vMin);
        vMax = std::max(vMax, box.vMax);
    }
    const size_t count = countOf(runs);
    uMin = std::max(uMin, -view);
    vMin = std::max(vMin, -view);
    uMax = std::min(uMax, view);
    vMax = std::min(vMax, view);
    grid.u0 = uMin;
    grid.v0 = vMin;
    if (count == 0 || !(uMax > uMin) || !(vMax > vMin)) {
        grid.nu = grid.nv = 1;
        grid.nuLimit = grid.nvLimit = 1;
        grid.invCell = 0;
        return spans(grid, runs);
    }
    const double width = uMax - uMin, height = vMax - vMin;
    // At least 32 x 32 cells: with few discs, coarser cells would make every ray test discs
    // that cover only a corner of its cell.
    const double targetCells = std::clamp(2.0 * static_cast<double>(count), 1024.0, double(1 << 22));
    double cell = squareRoot(width * height / targetCells);
    cell = std::max({cell, width / 4096, height / 4096});
    // A mesh's discs tile its surface, each overlapping its neighbours: with two cells a disc
    // they would span some 36 cells each. Cells of about two thirds of the typical (median)
    // disc's diameter list each in about six, and a ray's cell holds about three times the
    // discs over its point. (Spheres, which cover a scene sparsely, keep the cells above.)
    if (!grid.triangles.empty()) {
        std::vector<double> sample;
        const size_t step = std::max<size_t>(1, count / 4096);
        size_t k = 0, runFirst = 0;  // every step-th entry of them all
        for (const auto& run : runs) {
            for (; k < runFirst + run.size(); k += step) sample.push_back(double{run[k - runFirst].reach2});
            runFirst += run.size();
        }
        std::nth_element(sample.begin(), sample.begin() + static_cast<ptrdiff_t>(sample.size() / 2), sample.end());
        cell = std::max(cell, (2.0 / 3.0) * 2 * squareRoot(sample[sample.size() / 2]));
    }
    setLayout(grid, width, height, cell);
    // Coarser cells where the discs are large against them: filling the cells walks each
    // disc's rows (fillCells), so the rows that all discs span together must stay within
    // a few per disc, whatever their sizes.
    const double rowBudget = 16.0 * static_cast<double>(count) + 65536;
    Spans spanned = spans(grid, runs);
    while (grid.nv > 1 && spanned.rows > rowBudget) {
        cell *= 2;
        setLayout(grid, width, height, cell);
        spanned = spans(grid, runs);
    }
    return spanned;
}

// First open slot at or after i, over slots that close one by one (union-find with path
// halving); the last slot of each run is a sentinel that never closes.
class NextOpen {
public:
    explicit NextOpen(size_t slots) : m_next(slots) { std::iota(m_next.begin(), m_next.end(), uint32_t{0}); }
    uint32_t find(uint32_t i) {
        while (m_next[i] != i) {
            m_next[i] = m_next[m_next[i]];
            i = m_next[i];
        }
        return i;
    }
    void close(uint32_t i) { m_next[i] = i + 1; }

private:
    std::vector<uint32_t> m_next;
};

// Where a cell's list may end early. A ray reads its cell's entries nearest first and stops
// at the first whose tNear lies beyond its nearest hit, so a list may leave out
//  - hidden discs: one that starts (tNear) beyond the farthest point at which a sphere that
//    certainly covers the whole cell is hit, for every ray there hits that sphere first
//    (listed, as it starts nearer). That holds for the nearer root only, so only for rays
//    with tmin = -infinity and the exact method, where every decision is the exact one;
//  - everything past kMaxPerCell entries, or once the grid holds its budget of entries:
//    the list then ends in a kContinueInTree entry whose tNear is that of the first disc left
//    out, and a ray that gets that far goes on in the tree of every disc (buildTree).
constexpr uint32_t kMaxPerCell = 64;
// A mesh's cells are coarser (buildPlaneGrid): each lists some 35 discs, over a hundred where
// its surface folds at a silhouette; a ray stops at its first hit's depth, so a longer list
// costs little, and a tree over the discs of every list past 64 would take a third of them.
constexpr uint32_t kMaxPerMeshCell = 256;

// The farthest t at which any ray of cell (iu, iv) hits the sphere of e, each such ray
// certainly hitting it; infinity if some ray of the cell might miss it. A ray is in the
// cell when its computed (u, v) is, so the bounds are on the computed du, dv and on the
// plane kernel's g = radius2 - du^2 - dv^2, which errs by at most discriminantError: then
// g* >= g - discriminantError > 0 and t* = z* - sqrt(g*) <= z + coordinateError -
// sqrt(g - discriminantError). The 2^-40 margins exceed every rounding here by far.
double coveredDepth(const PlaneGrid& grid, const PlaneGrid::Entry& e, const PlaneGrid::SphereInPlane& ps,
                    int iu, int iv, double margin) {
    const double cell = 1.0 / grid.invCell;
    const double uLo = grid.u0 + iu * cell - margin, uHi = grid.u0 + (iu + 1) * cell + margin;
    const double vLo = grid.v0 + iv * cell - margin, vHi = grid.v0 + (iv + 1) * cell + margin;
    const double du = std::max(std::fabs(uLo - e.u), std::fabs(uHi - e.u));
    const double dv = std::max(std::fabs(vLo - e.v), std::fabs(vHi - e.v));
    const double q = (du * du + dv * dv) * (1 + 0x1p-40);
    const double gLow = ps.radius2 - q - ps.discriminantError - 0x1p-40 * (ps.radius2 + q + ps.discriminantError);
    if (!(gLow > 0)) return std::numeric_limits<double>::infinity();
    const double root = squareRoot(gLow) * (1 - 0x1p-40);
    const double far = ps.z + ps.coordinateError - root;
    return far + 0x1p-40 * (std::fabs(ps.z) + ps.coordinateError + root) + kUnderflowSlack;
}

// Items placed by cell, a counting sort in parts of the items on threads of their own: each
// part counts its items' cells, then places them in the cell's share of the parts' before it
// end, in any order within a cell (the caller sorts each cell's items). eachCellOf(j, f) calls
// f(c) for the cells of item j; start gets cells + 1 offsets (under 2^32 listings in all: the
// caller's budget). After counting, sized(total, longest), given the listings in all and the
// longest cell's, may refuse (false: nothing placed);
// place(slot, j) stores item j at slot. The first part counts, and places, in start itself
// (backwards from the end of its share of each cell, so that start ends as each cell's
// first): one array of a count a cell fewer at the build's peak. Every buffer a part fills is
// allocated here, on the calling thread: memory a thread of its own allocates stays in its
// malloc arena, resident, after it is freed.
template <typename EachCellOf, typename Sized, typename Place>
bool placeByCell(size_t items, size_t cells, std::vector<uint32_t>& start, const EachCellOf& eachCellOf,
                 const Sized& sized, const Place& place) {
    const int parts = preparationParts(items);
    start.assign(cells + 1, 0);
    std::vector<std::vector<uint32_t>> next(static_cast<size_t>(parts));
    for (int part = 1; part < parts; ++part) next[static_cast<size_t>(part)].assign(cells, 0);
    runParts(parts, [&](int part) {
        uint32_t* count = part == 0 ? start.data() : next[static_cast<size_t>(part)].data();
        for (size_t j = partBegin(items, parts, part); j < partBegin(items, parts, part + 1); ++j)
            eachCellOf(j, [&](size_t c) { ++count[c]; });
    });
    // The first part's share of cell c ends at start[c]; each other part's begins at its next[c].
    uint32_t total = 0, longest = 0;
    for (size_t c = 0; c < cells; ++c) {
        const uint32_t cellBegin = total;
        total += start[c];
        start[c] = total;
        for (int part = 1; part < parts; ++part) {
            uint32_t& count = next[static_cast<size_t>(part)][c];
            const uint32_t mine = count;
            count = total;
            total += mine;
        }
        longest = std::max(longest, total - cellBegin);
    }
    start[cells] = total;
    if (!sized(total, longest)) return false;
    runParts(parts, [&](int part) {
        const size_t first = partBegin(items, parts, part), end = partBegin(items, parts, part + 1);
        if (part == 0) {
            for (size_t j = end; j-- > first;) eachCellOf(j, [&](size_t c) { place(--start[c], j); });
            return;
        }
        std::vector<uint32_t>& slot = next[static_cast<size_t>(part)];
        for (size_t j = first; j < end; ++j) eachCellOf(j, [&](size_t c) { place(slot[c]++, j); });
    });
    return true;
}

// The bits of a depth (not NaN) as an unsigned integer in the same order, 0 and -0 alike.
uint64_t orderedBits(double t) {
    const uint64_t bits = std::bit_cast<uint64_t>(t + 0.0);  // (-0 + 0 is +0)
    return bits >> 63 ? ~bits : bits | (uint64_t{1} << 63);
}

// 128-bit keys for the ranking of short lists (a GCC and Clang extension, said so for -Wpedantic).
__extension__ typedef unsigned __int128 RankKey;

// Where a disc goes in a list: nearest first (tNear), equal depths in depth-first order (tie,
// the primitive's order or anything that rises with it): a strict total order.
struct ListKey {
    double tNear;
    uint32_t tie;
    bool operator<(const ListKey& o) const { return tNear != o.tNear ? tNear < o.tNear : tie < o.tie; }
};

// Every disc in every cell it touches, each list nearest first (keyOf(j): disc j's ListKey),
// what the grid holds when that fits the budget (the caller
// checked). A cell that would hold more than maxPerCell keeps its nearest maxPerCell and ends
// in a kContinueInTree entry (whose tNear is the next disc's) if mayTruncate; otherwise the
// result is false, and nothing placed. Then every list is what fillCells, hiding nothing,
// would leave: the first maxPerCell of the discs that touch the cell, nearest first.
// The discs are listed in the order they are stored in (the order of their cells, or a mesh's
// own), so that the listings a part writes, and the discs it reads, lie near each other; then
// each list is sorted on its own: a cell holds a few, or is cut to its nearest maxPerCell in
// time linear in its length (nth_element), so the whole stays linear.
template <typename KeyOf>
bool fillWholeLists(PlaneGrid& grid, std::vector<PlaneGrid::Entry>& entries, bool mayTruncate, uint32_t maxPerCell,
                    const KeyOf& keyOf) {
    const size_t cells = static_cast<size_t>(grid.nu) * static_cast<size_t>(grid.nv);
    const size_t discCount = entries.size();
    bool anyLong = false;
    auto eachCellOf = [&](size_t j, auto&& f) {
        const CellRange r = cellRange(grid, entries[j]);
        for (int iv = r.iv0; iv <= r.iv1; ++iv)
            for (int iu = r.iu0; iu <= r.iu1; ++iu) f(static_cast<size_t>(iv) * grid.nu + iu);
    };
    auto startsReady = [&](uint32_t total, uint32_t longest) {
        anyLong = longest > maxPerCell;
        if (anyLong && !mayTruncate) return false;
        grid.cellDiscs.resize(total);
        return true;
    };
    if (!placeByCell(discCount, cells, grid.cellStart, eachCellOf, startsReady,
                     [&](uint32_t slot, size_t j) { grid.cellDiscs[slot] = static_cast<uint32_t>(j); })) {
        releaseMemory(grid.cellStart);
        return false;
    }
    // Each list nearest first; a long one's nearest maxPerCell, and the next disc after them.
    uint32_t* listed = grid.cellDiscs.data();
    const int parts = preparationParts(grid.cellDiscs.size());
    auto nearer = [&](uint32_t a, uint32_t b) { return keyOf(a) < keyOf(b); };
    runParts(parts, [&](int part) {
        // A short list (most are) is ranked without branches on the order of its discs, which
        // is random (a sort by insertion would mispredict about once a disc): each disc's
        // place is the number of discs before it, on 128-bit keys (orderedBits of tNear, then
        // the tie, then the disc, so that all differ) compared as integers.
        constexpr size_t kShort = 16;
        RankKey key[kShort];
        for (size_t c = partBegin(cells, parts, part); c < partBegin(cells, parts, part + 1); ++c) {
            uint32_t* begin = listed + grid.cellStart[c];
            uint32_t* end = listed + grid.cellStart[c + 1];
            const size_t length = static_cast<size_t>(end - begin);
            if (length < 2) continue;
            if (length <= kShort) {
                for (size_t k = 0; k < length; ++k) {
                    const ListKey lk = keyOf(begin[k]);
                    key[k] = (static_cast<RankKey>(orderedBits(lk.tNear)) << 64) |
                             (static_cast<RankKey>(lk.tie) << 32) | begin[k];
                }
                for (size_t k = 0; k < length; ++k) {
                    size_t place = 0;
                    for (size_t i = 0; i < length; ++i) place += key[i] < key[k] ? 1 : 0;
                    begin[place] = static_cast<uint32_t>(key[k]);
                }
                continue;
            }
            if (length > maxPerCell) {
                std::nth_element(begin, begin + maxPerCell, end, nearer);
                end = begin + maxPerCell;
            }
            std::sort(begin, end, nearer);
        }
    });
    if (!anyLong) return true;
    // Long lists cut short, in place (a list never moves up): each ends in the entry of its
    // own that leads to the tree, after the discs (in cell order), whose tNear is the first
    // left out's.
    uint32_t to = 0;
    for (size_t c = 0; c < cells; ++c) {
        const uint32_t from = grid.cellStart[c], length = grid.cellStart[c + 1] - from;
        grid.cellStart[c] = to;
        const uint32_t kept = std::min(length, maxPerCell);
        std::copy(listed + from, listed + from + kept, listed + to);
        if (length > maxPerCell) {
            const double tNear = entries[listed[from + maxPerCell]].tNear;
            listed[to + maxPerCell] = static_cast<uint32_t>(entries.size());
            entries.push_back(PlaneGrid::makeEntry(0, 0, -1, tNear, PlaneGrid::kContinueInTree));
            to += maxPerCell + 1;
        } else {
            to += kept;
        }
    }
    grid.cellStart[cells] = to;
    grid.cellDiscs.resize(to);
    grid.cellDiscs.shrink_to_fit();
    grid.truncated = true;
    return true;
}

// The listings the grid may hold: with one kContinueInTree entry a cell at most they stay
// under 2^32 (cellStart's offsets are 32 bits): only a scene of some 500 million discs reaches
// that bound.
double listingBudget(size_t discs, size_t cells) {
    return std::min(8.0 * static_cast<double>(discs) + 4.0 * static_cast<double>(cells), 4e9 - static_cast<double>(cells));
}

// Lists the discs (entries, nearest first) in the cells they touch, leaving out what may be
// left out (above; hidden discs only if hideBehindCovers), in time and memory linear in the
// discs and the cells: each disc visits only the cells still open among those it touches.
// Where every list fits whole, within the budget and kMaxPerCell (most scenes),
// fillWholeLists lists them faster, and exactly as this would.
void fillCells(PlaneGrid& grid, std::vector<PlaneGrid::Entry>& entries, bool hideBehindCovers) {
    const uint32_t nu = static_cast<uint32_t>(grid.nu), nv = static_cast<uint32_t>(grid.nv);
    const size_t cells = static_cast<size_t>(nu) * nv;
    const double budget = listingBudget(entries.size(), cells);
    const double margin = 0x1p-40 * (std::fabs(grid.u0) + std::fabs(grid.v0) +
                                     (std::max(nu, nv) + 1.0) / grid.invCell);
    const double inf = std::numeric_limits<double>::infinity();

    std::vector<uint32_t> count(cells, 0);
    std::vector<double> hiddenBeyond(cells, inf);  // discs starting beyond this are hidden
    std::vector<double> continueFrom(cells, inf);  // the list ends in the tree from this tNear
    // Open cells: per row nu slots and a sentinel; open rows: nv slots and a sentinel.
    NextOpen openInRow(static_cast<size_t>(nv) * (nu + 1));
    NextOpen openRows(nv + 1);
    auto slotOf = [&](uint32_t iv, uint32_t iu) { return iv * (nu + 1) + iu; };
    auto close = [&](uint32_t iv, uint32_t iu) {
        openInRow.close(slotOf(iv, iu));
        if (openInRow.find(slotOf(iv, 0)) == slotOf(iv, nu)) openRows.close(iv);
    };
    // The cells of each disc in turn: placedCell[placedFrom[k] .. placedFrom[k + 1]).
    std::vector<uint32_t> placedCell;
    std::vector<size_t> placedFrom{0};
    placedFrom.reserve(entries.size() + 1);

    size_t k = 0;
    for (; k < entries.size() && static_cast<double>(placedCell.size()) < budget; ++k) {
        const PlaneGrid::Entry& e = entries[k];
        const CellRange r = cellRange(grid, e);
        // (spheres is read only where every primitive is a sphere: it may be empty otherwise)
        const bool mayCover = hideBehindCovers && grid.spheres[e.primitive].isSphere();
        for (uint32_t iv = openRows.find(static_cast<uint32_t>(r.iv0)); iv <= static_cast<uint32_t>(r.iv1);
             iv = openRows.find(iv + 1)) {
            const uint32_t last = slotOf(iv, static_cast<uint32_t>(r.iu1));
            for (uint32_t slot = openInRow.find(slotOf(iv, static_cast<uint32_t>(r.iu0))); slot <= last;
                 slot = openInRow.find(slot + 1)) {
                const uint32_t iu = slot - slotOf(iv, 0);
                const size_t c = static_cast<size_t>(iv) * nu + iu;
                if (e.tNear > hiddenBeyond[c]) {
                    grid.leavesOutHidden = true;
                    close(iv, iu);
                    continue;
                }
                if (count[c] == kMaxPerCell) {
                    continueFrom[c] = e.tNear;
                    close(iv, iu);
                    continue;
                }
                ++count[c];
                placedCell.push_back(static_cast<uint32_t>(c));
                if (mayCover)
                    hiddenBeyond[c] = std::min(hiddenBeyond[c], coveredDepth(grid, e, grid.spheres[e.primitive], static_cast<int>(iu),
                                                                             static_cast<int>(iv), margin));
            }
        }
        placedFrom.push_back(placedCell.size());
    }
    if (k < entries.size()) {
        // Out of budget: every open cell's list ends here (or hides the rest).
        const double from = entries[k].tNear;
        for (uint32_t iv = openRows.find(0); iv < nv; iv = openRows.find(iv + 1))
            for (uint32_t slot = openInRow.find(slotOf(iv, 0)); slot < slotOf(iv, nu); slot = openInRow.find(slot + 1)) {
                const size_t c = static_cast<size_t>(iv) * nu + (slot - slotOf(iv, 0));
                if (from > hiddenBeyond[c])
                    grid.leavesOutHidden = true;
                else
                    continueFrom[c] = from;
                close(iv, slot - slotOf(iv, 0));
            }
    }
    releaseMemory(hiddenBeyond);

    // Counting sort by cell, stable: each cell's discs stay nearest first.
    grid.cellStart.assign(cells + 1, 0);
    for (size_t c = 0; c < cells; ++c) {
        const bool continues = continueFrom[c] != inf;
        grid.truncated = grid.truncated || continues;
        grid.cellStart[c + 1] = grid.cellStart[c] + count[c] + (continues ? 1 : 0);
    }
    releaseMemory(count);
    grid.cellDiscs.resize(grid.cellStart[cells]);
    std::vector<uint64_t> next(grid.cellStart.begin(), grid.cellStart.end() - 1);
    for (size_t j = 0; j < k; ++j)
        for (size_t p = placedFrom[j]; p < placedFrom[j + 1]; ++p)
            grid.cellDiscs[next[placedCell[p]]++] = static_cast<uint32_t>(j);
    // The entries that end lists early go after the discs (finish builds the tree over those).
    for (size_t c = 0; c < cells; ++c)
        if (continueFrom[c] != inf) {
            grid.cellDiscs[next[c]] = static_cast<uint32_t>(entries.size());
            entries.push_back(PlaneGrid::makeEntry(0, 0, -1, continueFrom[c], PlaneGrid::kContinueInTree));
        }
}

// The tree over entries[begin, end): a disc around the centres' box that holds every disc
// (its reach widened past the roundings of the ray's test, by 2^-40, far more than they
// err), then halves split at a median: of the wider side of the centres' box, or of tNear
// where the discs are wider than that box (a stack, shells), since halving in the plane
// would not shrink them. Returns the node's index.
uint32_t buildTree(std::vector<PlaneGrid::TreeNode>& nodes, const std::vector<PlaneGrid::Entry>& discs,
                   std::vector<uint32_t>& order, size_t begin, size_t end) {
    const uint32_t self = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    auto entry = [&](size_t i) -> const PlaneGrid::Entry& { return discs[order[i]]; };
    double uLo = entry(begin).u, uHi = uLo, vLo = entry(begin).v, vHi = vLo;
    double tNear = entry(begin).tNear;
    for (size_t i = begin + 1; i < end; ++i) {
        uLo = std::min(uLo, entry(i).u);
        uHi = std::max(uHi, entry(i).u);
        vLo = std::min(vLo, entry(i).v);
        vHi = std::max(vHi, entry(i).v);
        tNear = std::min(tNear, double{entry(i).tNear});
    }
    const double cu = uLo + (uHi - uLo) * 0.5, cv = vLo + (vHi - vLo) * 0.5;
    double reach = 0, widest = 0;
    for (size_t i = begin; i < end; ++i) {
        const double du = entry(i).u - cu, dv = entry(i).v - cv;
        const double own = squareRoot(double{entry(i).reach2});
        reach = std::max(reach, squareRoot(du * du + dv * dv) + own);
        widest = std::max(widest, own);
    }
    reach = reach * (1 + 0x1p-40) + kUnderflowSlack;
    nodes[self] = {cu, cv, reach * reach * (1 + 0x1p-40), tNear, static_cast<uint32_t>(begin),
                   static_cast<uint32_t>(end - begin)};
    if (end - begin <= 4) return self;
    const size_t mid = begin + (end - begin) / 2;
    const int axis = std::max(uHi - uLo, vHi - vLo) <= widest ? 2 : uHi - uLo >= vHi - vLo ? 0 : 1;
    std::nth_element(order.begin() + static_cast<ptrdiff_t>(begin), order.begin() + static_cast<ptrdiff_t>(mid),
                     order.begin() + static_cast<ptrdiff_t>(end), [&](uint32_t x, uint32_t y) {
                         const PlaneGrid::Entry& a = discs[x];
                         const PlaneGrid::Entry& b = discs[y];
                         return axis == 0 ? a.u < b.u : axis == 1 ? a.v < b.v : a.tNear < b.tNear;
                     });
    buildTree(nodes, discs, order, begin, mid);
    const uint32_t right = buildTree(nodes, discs, order, mid, end);
    nodes[self].first = right;
    nodes[self].count = 0;
    return self;
}

// The grid keeps the discs (the first discCount of entries; fillCells added the rest), and
// builds the tree over them if some list ends early.
// reorderDiscs: the entries are nearest first (fillCells), to be stored by their cells;
// reorderTriangles: the triangles' kernel data are not in the order of the discs yet (they
// are in primitive order, which for a mesh in primitive order is already one of neighbours).
void finish(PlaneGrid& grid, std::vector<PlaneGrid::Entry> entries, size_t discCount, bool reorderDiscs,
            bool reorderTriangles) {
    // The discs stored in the order of the cells their centres lie in (a stable counting sort)
    // rather than nearest first: a cell's discs overlap it, so they then lie near each other
    // in memory, and a ray reads a few cache lines for them instead of one each. The lists
    // keep their order (nearest first); only the indices in them change.
    const size_t cells = static_cast<size_t>(grid.nu) * static_cast<size_t>(grid.nv);
    if (discCount >= 4096 && cells > 1 && reorderDiscs) {
        auto cellOfCentre = [&](const PlaneGrid::Entry& e) { return centreCell(grid, e); };
        std::vector<uint32_t> place(cells + 1, 0);
        for (size_t j = 0; j < discCount; ++j) ++place[cellOfCentre(entries[j]) + 1];
        std::partial_sum(place.begin(), place.end(), place.begin());
        std::vector<uint32_t> newIndex(discCount);
        std::vector<PlaneGrid::Entry> spatial(entries.size());
        for (size_t j = 0; j < discCount; ++j) {
            newIndex[j] = place[cellOfCentre(entries[j])]++;
            spatial[newIndex[j]] = entries[j];
        }
        std::copy(entries.begin() + static_cast<ptrdiff_t>(discCount), entries.end(),
                  spatial.begin() + static_cast<ptrdiff_t>(discCount));  // the kContinueInTree entries stay
        entries = std::move(spatial);
        const int parts = preparationParts(grid.cellDiscs.size());
        runParts(parts, [&](int part) {
            const size_t end = partBegin(grid.cellDiscs.size(), parts, part + 1);
            for (size_t i = partBegin(grid.cellDiscs.size(), parts, part); i < end; ++i)
                if (grid.cellDiscs[i] < discCount) grid.cellDiscs[i] = newIndex[grid.cellDiscs[i]];
        });
    }
    grid.discs = std::move(entries);
    // The triangles' kernel data in the same order as their discs, for the same reason.
    if (!grid.triangles.empty() && reorderTriangles) {
        std::vector<TriangleInPlane> ordered;
        ordered.reserve(grid.triangles.size());
        for (size_t j = 0; j < discCount; ++j) {
            PlaneGrid::Entry& e = grid.discs[j];
            if (e.triangle == PlaneGrid::kNoTriangle) continue;
            ordered.push_back(grid.triangles[e.triangle]);
            e.triangle = static_cast<uint32_t>(ordered.size() - 1);
        }
        grid.triangles = std::move(ordered);
    }
    if (!grid.truncated || discCount == 0) return;
    // The tree needs only the discs a ray of a truncated cell may meet: those that touch one
    // (a ray goes on in the tree only from such a cell, and meets only discs that touch its
    // cell). Counted over each disc's cells with a summed-area table of the truncated cells,
    // in constant time a disc: all of them for a stack, a few for a mesh's silhouettes.
    const size_t nu = static_cast<size_t>(grid.nu), nv = static_cast<size_t>(grid.nv);
    std::vector<uint32_t> summed((nu + 1) * (nv + 1), 0);  // truncated cells below and left of (iu, iv)
    for (size_t iv = 0; iv < nv; ++iv)
        for (size_t iu = 0; iu < nu; ++iu) {
            const size_t c = iv * nu + iu;
            const bool truncatedCell = grid.cellStart[c + 1] > grid.cellStart[c] &&
                                       grid.cellEntry(grid.cellStart[c + 1] - 1).primitive == PlaneGrid::kContinueInTree;
            summed[(iv + 1) * (nu + 1) + iu + 1] = summed[iv * (nu + 1) + iu + 1] + summed[(iv + 1) * (nu + 1) + iu] -
                                                   summed[iv * (nu + 1) + iu] + (truncatedCell ? 1 : 0);
        }
    for (uint32_t j = 0; j < discCount; ++j) {
        const CellRange r = cellRange(grid, grid.discs[j]);
        const size_t u0 = static_cast<size_t>(r.iu0), u1 = static_cast<size_t>(r.iu1) + 1;
        const size_t v0 = static_cast<size_t>(r.iv0), v1 = static_cast<size_t>(r.iv1) + 1;
        if (summed[v1 * (nu + 1) + u1] - summed[v0 * (nu + 1) + u1] - summed[v1 * (nu + 1) + u0] + summed[v0 * (nu + 1) + u0] > 0)
            grid.treeDiscs.push_back(j);
    }
    releaseMemory(summed);
    if (grid.treeDiscs.empty()) return;  // (a truncated cell has discs: not reached)
    grid.treeDiscs.shrink_to_fit();
    grid.tree.reserve(grid.treeDiscs.size() / 2 + 1);
    buildTree(grid.tree, grid.discs, grid.treeDiscs, 0, grid.treeDiscs.size());
}

// Spheres with exactly the same centre (however written: scene_number.h) never show but for
// the largest, for tmin = -infinity: a line that meets the smaller one meets the larger one
// strictly earlier; of equal ones the earliest in depth-first order wins every tie. So they
// are left out of the grid (which then holds for the plane kernel alone): where doubles
// cannot tell their radii apart, every pixel they cover would take exact arithmetic once for
// each of them; where they can, each pixel would still test every shell below the outermost.
// Two kinds of candidates are found without a search over the whole scene: neighbours in
// depth-first order (shells as one writes them), and entries whose tNear are nearly equal
// (radii closer than doubles separate: equal centres have equal plane coordinates in double,
// so such spheres are neighbours in the entries sorted by tNear).
void hideInnerConcentricSpheres(const std::vector<FlatPrimitive>& primitives, PlaneGrid& grid,
                                std::vector<PlaneGrid::Entry>& entries) {
    std::vector<bool> hidden(primitives.size(), false);
    bool any = false;
    // Of a and b, same centre, hides the one that cannot show; returns whether a is hidden.
    auto hideInner = [&](uint32_t a, uint32_t b) {
        const FlatPrimitive& pa = primitives[a];
        const FlatPrimitive& pb = primitives[b];
        const int s = pa.sphere()->compareExactRadius(*pb.sphere());
        const bool aHidden = s < 0 || (s == 0 && pb.order < pa.order);
        hidden[aHidden ? a : b] = true;
        any = true;
        return aHidden;
    };
    // Runs in depth-first order: the largest of a run survives it.
    uint32_t keeper = 0;
    for (uint32_t i = 1; i < primitives.size(); ++i) {
        const Sphere* s = primitives[i].sphere();
        const Sphere* k = primitives[keeper].sphere();
        if (s && k && s->hasSameExactCenter(*k)) {
            if (!hideInner(keeper, i)) continue;
        }
        keeper = i;
    }
    // Nearly equal tNear: runs of entries within a window of the first one's tNear (radii equal
    // to within 2^-20 of the reach; beyond that the doubles decide), sorted by plane
    // coordinates so that equal centres are neighbours: each run costs m log m, even when a
    // whole layer of equal spheres shares one tNear.
    std::vector<size_t> run;
    for (size_t a = 0; a < entries.size();) {
        const double window = std::fabs(entries[a].tNear) * 0x1p-40 + squareRoot(double{entries[a].reach2}) * 0x1p-20;
        size_t end = a + 1;
        while (end < entries.size() && entries[end].tNear - entries[a].tNear <= window) ++end;
        if (end - a > 1) {
            run.clear();
            for (size_t k = a; k < end; ++k)
                if (primitives[entries[k].primitive].isSphere) run.push_back(k);
            auto key = [&](size_t k) {
                return std::array<double, 3>{entries[k].u, entries[k].v, grid.spheres[entries[k].primitive].z};
            };
            std::sort(run.begin(), run.end(), [&](size_t x, size_t y) {
                return key(x) != key(y) ? key(x) < key(y) : entries[x].primitive < entries[y].primitive;
            });
            for (size_t k = 1, keep = 0; k < run.size(); ++k) {
                const uint32_t ik = entries[run[k]].primitive, ikeep = entries[run[keep]].primitive;
                if (hidden[ik]) continue;
                if (!hidden[ikeep] && key(run[k]) == key(run[keep]) &&
                    primitives[ikeep].sphere()->hasSameExactCenter(*primitives[ik].sphere()) &&
                    !hideInner(ikeep, ik))
                    continue;
                keep = k;
            }
        }
        a = end;
    }
    if (!any) return;
    size_t kept = 0;
    for (size_t a = 0; a < entries.size(); ++a)
        if (!hidden[entries[a].primitive]) entries[kept++] = entries[a];
    entries.resize(kept);
    grid.leavesOutHidden = true;
}

// The entries (the parts' vectors, emptied) stored in the order of the cells their centres
// lie in: a cell's discs overlap it, so they then lie near each other in memory, and a ray
// reads a few cache lines for them instead of one each. In two passes, each part on a thread
// of its own and each pass's working set in cache: every part's entries scattered into bands
// of 1024 consecutive cells (a few thousand places to write to, not one per cell), then each
// band counting-sorted by cell on its own. Deterministic: within a cell, the entries keep
// their order.
std::vector<PlaneGrid::Entry> storeByCentreCell(const PlaneGrid& grid, std::vector<std::vector<PlaneGrid::Entry>>& partEntries) {
    const size_t cells = static_cast<size_t>(grid.nu) * static_cast<size_t>(grid.nv);
    constexpr size_t kBandCells = 1024;
    const size_t bands = (cells + kBandCells - 1) / kBandCells;
    const int parts = static_cast<int>(partEntries.size());
    auto bandOf = [&](const PlaneGrid::Entry& e) { return centreCell(grid, e) / kBandCells; };
    std::vector<std::vector<size_t>> next(partEntries.size(), std::vector<size_t>(bands, 0));
    runParts(parts, [&](int part) {
        std::vector<size_t>& count = next[static_cast<size_t>(part)];
        for (const auto& e : partEntries[static_cast<size_t>(part)]) ++count[bandOf(e)];
    });
    std::vector<size_t> bandStart(bands + 1, 0);
    size_t total = 0;
    for (size_t b = 0; b < bands; ++b) {
        bandStart[b] = total;
        for (auto& count : next) {
            const size_t mine = count[b];
            count[b] = total;
            total += mine;
        }
    }
    bandStart[bands] = total;
    std::vector<PlaneGrid::Entry> stored(total);
    runParts(parts, [&](int part) {
        std::vector<size_t>& slot = next[static_cast<size_t>(part)];
        for (const auto& e : partEntries[static_cast<size_t>(part)]) stored[slot[bandOf(e)]++] = e;
    });
    releaseMemory(partEntries);
    releaseMemory(next);
    const int sortParts = preparationParts(total);
    runParts(sortParts, [&](int part) {
        std::vector<PlaneGrid::Entry> band;
        std::vector<uint32_t> slot(kBandCells + 1);
        for (size_t b = partBegin(bands, sortParts, part); b < partBegin(bands, sortParts, part + 1); ++b) {
            const size_t begin = bandStart[b], end = bandStart[b + 1];
            if (end - begin < 2) continue;
            band.assign(stored.begin() + static_cast<ptrdiff_t>(begin), stored.begin() + static_cast<ptrdiff_t>(end));
            std::fill(slot.begin(), slot.end(), 0);
            for (const auto& e : band) ++slot[centreCell(grid, e) - b * kBandCells + 1];
            std::partial_sum(slot.begin(), slot.end(), slot.begin());
            for (const auto& e : band) stored[begin + slot[centreCell(grid, e) - b * kBandCells]++] = e;
        }
    });
    return stored;
}

// The same for entries in one vector.
void storeByCentreCell(const PlaneGrid& grid, std::vector<PlaneGrid::Entry>& entries) {
    std::vector<std::vector<PlaneGrid::Entry>> one(1);
    one[0] = std::move(entries);
    entries = storeByCentreCell(grid, one);
}

// Whether hideInnerConcentricSpheres might hide any sphere: two spheres neighbours in
// depth-first order with the same exact centre, or two entries with the same plane
// coordinates (it hides no others). Entries with the same (u, v) share a centre cell: each
// cell's run (the entries stored by storeByCentreCell) is compared within itself, a few
// entries each (a crowded cell answers "maybe" at once).
bool mayHideConcentric(const std::vector<FlatPrimitive>& primitives, const PlaneGrid& grid,
                       const std::vector<PlaneGrid::Entry>& entries) {
    constexpr size_t kCrowdedCell = 64;
    std::atomic<bool> may{false};
    const int neighbourParts = preparationParts(primitives.size());
    runParts(neighbourParts, [&](int part) {
        const size_t end = partBegin(primitives.size(), neighbourParts, part + 1);
        for (size_t i = std::max<size_t>(1, partBegin(primitives.size(), neighbourParts, part)); i < end; ++i) {
            const Sphere* s = primitives[i].sphere();
            const Sphere* k = primitives[i - 1].sphere();
            if (s && k && s->hasSameExactCenter(*k)) {
                may = true;
                return;
            }
        }
    });
    if (may) return true;
    // Each part takes the cells whose runs start in its share of the entries.
    const int parts = preparationParts(entries.size());
    runParts(parts, [&](int part) {
        std::vector<std::array<double, 2>> places;
        std::vector<std::array<double, 3>> keys;
        size_t begin = partBegin(entries.size(), parts, part);
        const size_t last = partBegin(entries.size(), parts, part + 1);
        while (begin > 0 && begin < last && centreCell(grid, entries[begin]) == centreCell(grid, entries[begin - 1])) ++begin;
        for (size_t end; begin < last && !may.load(std::memory_order_relaxed); begin = end) {
            const size_t cell = centreCell(grid, entries[begin]);
            for (end = begin + 1; end < entries.size() && centreCell(grid, entries[end]) == cell;) ++end;
            if (end - begin < 2) continue;
            // Many centres in one cell (discs piled up): the scene is not one of scattered
            // discs, and the sort by depth settles it, in linear time, rather than sorts here.
            if (end - begin > kCrowdedCell) {
                may = true;
                return;
            }
            // The plane coordinates first (in the entries, near each other), the depths (in
            // spheres, by primitive) only where two share them.
            places.clear();
            for (size_t j = begin; j < end; ++j) places.push_back({entries[j].u, entries[j].v});
            std::sort(places.begin(), places.end());
            if (std::adjacent_find(places.begin(), places.end()) == places.end()) continue;
            keys.clear();
            for (size_t j = begin; j < end; ++j)
                if (primitives[entries[j].primitive].isSphere)
                    keys.push_back({entries[j].u, entries[j].v, grid.spheres[entries[j].primitive].z});
            std::sort(keys.begin(), keys.end());
            if (std::adjacent_find(keys.begin(), keys.end()) != keys.end()) may = true;
        }
    });
    return may;
}

// The entries (each primitive's at most once) nearest first, equal depths in depth-first
// order. depthFirst: the primitives' orders rise with their indices, so that the order is a
// stable radix sort's (linear) from primitive order, which the entries are put back in first.
void sortNearestFirst(std::vector<PlaneGrid::Entry>& entries, const std::vector<FlatPrimitive>& primitives,
                      bool depthFirst) {
    if (!depthFirst) {
        std::sort(entries.begin(), entries.end(), [&](const auto& a, const auto& b) {
            if (a.tNear != b.tNear) return a.tNear < b.tNear;
            return primitives[a.primitive].order < primitives[b.primitive].order;
        });
        return;
    }
    if (!std::is_sorted(entries.begin(), entries.end(),
                        [](const auto& a, const auto& b) { return a.primitive < b.primitive; })) {
        std::vector<uint32_t> slot(primitives.size() + 1, 0);
        for (const auto& e : entries) slot[e.primitive + 1] = 1;
        std::partial_sum(slot.begin(), slot.end(), slot.begin());
        std::vector<PlaneGrid::Entry> inOrder(entries.size());
        for (const auto& e : entries) inOrder[slot[e.primitive]] = e;
        entries = std::move(inOrder);
    }
    std::vector<double> depths(entries.size());
    for (size_t k = 0; k < entries.size(); ++k) depths[k] = entries[k].tNear;
    const std::vector<uint32_t> order = nearestFirstOrder(depths);
    releaseMemory(depths);
    std::vector<PlaneGrid::Entry> sorted(entries.size());
    for (size_t k = 0; k < entries.size(); ++k) sorted[k] = entries[order[k]];
    entries = std::move(sorted);
}

}  // namespace

std::unique_ptr<PlaneGrid> buildPlaneGrid(const std::vector<FlatPrimitive>& primitives,
                                          const RayContext& context) {
    const ParallelRays& rays = *context.parallel;
    auto grid = std::make_unique<PlaneGrid>();
    grid->contextId = context.id != 0 ? context.id : std::numeric_limits<uint64_t>::max();
    grid->exactKernel = context.arithmetic.exact;
    const glm::dvec3& c = rays.planeOrigin;
    const double cMax = std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
    const bool single = context.arithmetic.singlePrecision;
    // Rays start within extent of the plane origin: discs beyond cannot be hit.
    const double view = rays.extent * (1 + 16 * kUnitRoundoff) + context.originError * 4;
    grid->view = view;

    // The rays' own plane coordinates err by gamma(4) of their magnitude (Ray); with an exact
    // frame only rays of the view itself are decided here, so that bound is independent of
    // the camera's distance (view also covers world-space origins, which err with it).
    const double rayExtent = rays.extent * (1 + 16 * kUnitRoundoff);
    std::optional<exact::ExactRay> frameRay;  // any exact ray of the frame: its field and frame
    if (grid->exactKernel && context.exactSource) {
        frameRay = context.exactSource->exactRay(ScreenSample{});
        grid->exactFrame = frameRay->plane != nullptr;
    }
    grid->rayLimit = grid->exactFrame ? rayExtent : view;

    // A primitive's plane coordinates in double (worked out twice for the few it takes to find
    // the first sphere placed exactly, rather than kept: a temporary per primitive would add
    // to the peak memory of a large scene).
    struct Placed {
        double u = 0, v = 0, z = 0, radius = 0, pad = 0, err = 0;
        bool skip = false;
        bool inExactFrame = false;  // a sphere whose coordinates are worked out exactly
    };
    auto placeInDouble = [&](uint32_t i) {
        const FlatPrimitive& prim = primitives[i];
        Placed p;
        glm::dvec3 center;
        double pMax;
        if (prim.sphere()) {
            center = prim.sphere()->getCenter();
            p.radius = prim.sphere()->getRadius();
            pMax = std::max({std::fabs(center.x), std::fabs(center.y), std::fabs(center.z)});
        } else {
            // Any other primitive: the sphere around its bounding box.
            const BoundingBox box = prim.object->boundingBox();
            if (box.empty() || box.unbounded()) {  // unbounded: in the group's own list
                p.skip = true;
                return p;
            }
            center = box.center();
            const glm::dvec3 half = (box.max - box.min) * 0.5;
            p.radius = squareRoot(glm::dot(half, half)) * (1 + 4 * kUnitRoundoff);
            // Or the object's own, where it knows a tighter one (its centre is in the box).
            if (const auto sphere = prim.object->boundingSphere()) {
                center = sphere->centre;
                p.radius = sphere->radius;
            }
            pMax = std::max({std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.min.z),
                             std::fabs(box.max.x), std::fabs(box.max.y), std::fabs(box.max.z)});
        }
        const glm::dvec3 rel = center - c;
        p.u = glm::dot(rel, rays.axisU);
        p.v = glm::dot(rel, rays.axisV);
        p.z = glm::dot(rel, rays.direction);
        // How far the computed plane coordinates (of this centre, and of a ray origin, which
        // is computed from u and v within originError) may be from the exact ones: the
        // rounding of the inputs and of the dot products (gamma(4) of the magnitudes) and the
        // basis error over the distance; quadrupled, since a generous pad costs only a few
        // extra candidates, which the exact test then rejects.
        const double distance = std::fabs(rel.x) + std::fabs(rel.y) + std::fabs(rel.z);
        p.pad = 4 * (context.originError + (distance + 2 * rays.extent) * (2 * rays.basisError + gamma(4)) +
                     gamma(2) * (pMax + cMax) + kUnderflowSlack);
        if (single)  // single precision errs near silhouettes by about 2^-24 of the magnitudes
            p.pad += 0x1p-16 * (pMax + cMax + p.radius + distance + rays.extent);
        if (prim.sphere()) {
            // |u - u*| for u = fl(fl(center - c) . axisU), u* = (center* - c*) . axisU*: the
            // rounded inputs (u (|center| + |c|) per component), the subtraction and the dot
            // product (gamma(4) of |rel|), and the basis error over |rel|; with L1 norms for
            // Euclidean ones and 4 for the factors of sqrt(3), the same for v and z.
            const double nc = std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z);
            const double np = std::fabs(center.x) + std::fabs(center.y) + std::fabs(center.z);
            p.err = roundBoundUp(4 * (kUnitRoundoff * (np + nc) + distance * (rays.basisError + gamma(4))));
            // Coordinates coarser than 2^-24 of the radius (a camera far from the sphere, or a
            // sphere far from the origin) would leave the kernel undecided at a visible share
            // of its pixels: those are worked out exactly, once.
            p.inExactFrame = grid->exactFrame && p.err > 0x1p-24 * p.radius;
        }
        return p;
    };
    // (Only a sphere can be, and only with an exact frame. Searched in parts, each part from
    // its first primitive until it finds one or reaches one an earlier part found.)
    std::optional<uint32_t> firstInExactFrame;
    if (grid->exactFrame) {
        const int searchParts = preparationParts(primitives.size());
        std::atomic<uint32_t> first{std::numeric_limits<uint32_t>::max()};
        runParts(searchParts, [&](int part) {
            const size_t end = partBegin(primitives.size(), searchParts, part + 1);
            for (size_t i = partBegin(primitives.size(), searchParts, part); i < end; ++i) {
                if ((i & 1023) == 0 && first.load(std::memory_order_relaxed) < i) return;
                if (primitives[i].sphere() && placeInDouble(static_cast<uint32_t>(i)).inExactFrame) {
                    uint32_t seen = first.load();
                    while (i < seen && !first.compare_exchange_weak(seen, static_cast<uint32_t>(i))) {
                    }
                    return;
                }
            }
        });
        if (first.load() != std::numeric_limits<uint32_t>::max()) firstInExactFrame = first.load();
    }

    // The depth origin: for spheres placed exactly, the exact depth t0 = s0 |D| of the first
    // one's centre (D the camera's direction as written, |D| = sqrt(delta): every centre's
    // depth is a rational multiple of it, see PlaneFrame), so that the others' offsets from it
    // are exact differences of rationals, times |D|.
    exact::Number originInField;  // t0 as an element of the field
    if (firstInExactFrame) {
        const exact::Tower& field = frameRay->field;
        const exact::Number& root = frameRay->plane->direction.root;  // |D|
        const auto rootValue = roundedInField(field, root);
        size_t term = 0;  // the one basis element of root: 1 or sqrt(R_k)
        int terms = 0;
        for (size_t k = 0; k < root.size(); ++k)
            if (sgn(root[k]) != 0) {
                term = k;
                ++terms;
            }
        const bool oneTerm = terms == 1 && (term & (term - 1)) == 0;
        int level = 0;
        while (term > (size_t{1} << level)) ++level;
        const bool rationalRadicand = term == 0 || exact::isRational(field.radicand(level));
        std::unique_ptr<Sphere::ExactInFrame> holder;
        const exact::Number& pz = primitives[*firstInExactFrame].sphere()->inFrame(*frameRay, holder).pz;
        if (rootValue && oneTerm && rationalRadicand) {
            const exact::Rational s0 = pz[term] / root[term];
            const exact::Rational scale = s0 * root[term];
            grid->origin = std::make_unique<DepthOrigin>(scale, term == 0 ? exact::Rational(1) : field.radicand(level)[0]);
            originInField = field.scale(root, s0);
        }
    }
    const bool anyInExactFrame = grid->origin != nullptr;  // else every sphere stays in double
    const DepthOrigin* origin = grid->origin.get();

    // Triangles take the plane's triangle kernel where every decision is the exact one (the
    // exact method, rays rebuilt exactly): their discs are then their corners' in the plane.
    std::optional<TrianglePlacer> trianglePlacer;
    if (grid->exactKernel && context.exactSource) trianglePlacer.emplace(primitives, rays, gamma(4) * grid->rayLimit);
    if (!trianglePlacer || !trianglePlacer->allTriangles()) grid->spheres.resize(primitives.size());
    // A triangle's entry from its placement; false if no ray of the grid can see it.
    auto placeTriangle = [&](uint32_t i, const TrianglePlacer::Placement& p, std::vector<PlaneGrid::Entry>& entries,
                             std::vector<TriangleInPlane>& triangles) {
        if (std::fabs(p.u) - p.reach > view || std::fabs(p.v) - p.reach > view) return;
        Bounded near = p.zNear;
        if (origin) near = near - origin->approx();
        // value - error, lowered past the rounding of that difference.
        const double tNear = (near.value - near.error) - 4 * kUnitRoundoff * (std::fabs(near.value) + near.error) -
                             kUnderflowSlack;
        entries.push_back(PlaneGrid::makeEntry(p.u, p.v, p.reach * p.reach * (1 + 4 * kUnitRoundoff), tNear, i,
                                               static_cast<uint32_t>(triangles.size())));
        triangles.push_back(p.plane);
    };
    // Each primitive's entry, if it may be seen (and its SphereInPlane): in parts on threads of
    // their own when every sphere stays in double (exact placements share the frame's field),
    // each part's entries in primitive order, joined in part order.
    auto placeEntry = [&](uint32_t i, std::vector<PlaneGrid::Entry>& entries, std::vector<TriangleInPlane>& triangles,
                          TrianglePlacer::Cache& cache) {
        const FlatPrimitive& prim = primitives[i];
        if (trianglePlacer)
            if (const Triangle* triangle = TrianglePlacer::triangleOf(prim)) {
                if (const auto placed = trianglePlacer->place(*triangle, cache)) placeTriangle(i, *placed, entries, triangles);
                return;
            }
        Placed p = placeInDouble(i);
        if (p.skip) return;
        p.inExactFrame = p.inExactFrame && anyInExactFrame;
        double z = p.z;
        double zError = 0;  // of z as an offset from the origin, beyond p.err
        std::optional<Bounded> u, v, zOffset;
        if (p.inExactFrame) {
            // The centre's exact plane coordinates, rounded: errors of their own magnitude.
            std::unique_ptr<Sphere::ExactInFrame> holder;
            const Sphere::ExactInFrame& exactPlace = prim.sphere()->inFrame(*frameRay, holder);
            const exact::Tower& field = frameRay->field;
            u = roundedInField(field, exactPlace.pu);
            v = roundedInField(field, exactPlace.pv);
            zOffset = roundedInField(field, field.sub(exactPlace.pz, originInField));
        }
        if (u && v && zOffset) {
            p.u = u->value;
            p.v = v->value;
            z = zOffset->value;
            p.err = std::max({u->error, v->error, zOffset->error});
            // Past the disc test only the plane kernel (tmin = -infinity) meets this sphere: the
            // pad covers its coordinates and the rays' (gamma(4) of rayExtent).
            p.pad = 4 * (p.err + gamma(4) * rayExtent + kUnderflowSlack);
            grid->leavesOutHidden = true;
        } else if (origin) {
            // Measured from the origin: t0's rounding and the subtraction's.
            const Bounded offset = Bounded{p.z, 0} - origin->approx();
            z = offset.value;
            zError = offset.error;
        }
        const double reach = (p.radius + p.pad) * (1 + 4 * kUnitRoundoff);
        if (std::fabs(p.u) - reach > view || std::fabs(p.v) - reach > view) return;
        const double reach2 = reach * reach * (1 + 4 * kUnitRoundoff);
        const Bounded near = Bounded{z, zError} - exactly(reach);
        const PlaneGrid::Entry entry = PlaneGrid::makeEntry(p.u, p.v, reach2, near.value - near.error, i);
        entries.push_back(entry);
        if (prim.sphere()) {
            // The plane kernel's g = r^2 - du^2 - dv^2 (considerInPlane, group.cpp) errs by at most
            //   2 (4u r^2 + e_u (2|du| + e_u) + e_v (2|dv| + e_v) + gamma(2) q + u |g|),
            // the errors of u (gamma(4)|u|, see Ray) and of the centre's coordinates followed
            // through |du'^2 - du^2| <= e (2|du'| + e), plus the roundings of r^2 and of the
            // sums, doubled for the roundings of the bound itself. For every ray of the grid
            // |u|, |v| <= rayLimit and, past its disc test, q <= the entry's reach2 (reach2
            // rounded up to a float, 2^-23 above it at most), so |du|, |dv| <= reach (1 + 2^-22)
            // and |g| <= r^2 + that reach2: one bound serves all, worked out here.
            const double r2 = p.radius * p.radius;
            const double tested = double{entry.reach2};  // what the disc test compares with
            const double duMax = reach * (1 + PlaneGrid::kTestedReachSlack);
            const double eu = p.err + gamma(4) * grid->rayLimit + kUnitRoundoff * duMax;
            const double eg = roundBoundUp(2 * (4 * kUnitRoundoff * r2 + 2 * eu * (2 * duMax + eu) +
                                                gamma(2) * tested + kUnitRoundoff * (r2 + tested)) +
                                           kUnderflowSlack);
            const float coordinateError = roundUpToFloat(roundBoundUp(p.err + zError));
            const float discriminantError = roundUpToFloat(eg);
            // (Bounds past float's range: the sphere's own code decides it, as it would any ray.)
            if (std::isfinite(coordinateError) && std::isfinite(discriminantError))
                grid->spheres[i] = {z, r2, coordinateError, discriminantError};
        }
    };
    const int parts = anyInExactFrame ? 1 : preparationParts(primitives.size());
    std::vector<std::vector<PlaneGrid::Entry>> partEntries(static_cast<size_t>(parts));
    std::vector<std::vector<TriangleInPlane>> partTriangles(static_cast<size_t>(parts));
    // Allocated here, not on the parts' threads (fillWholeLists says why); the first part's
    // vector gathers all: room for every primitive, as before.
    for (int part = 0; part < parts; ++part)
        partEntries[static_cast<size_t>(part)].reserve(
            part == 0 ? primitives.size()
                      : partBegin(primitives.size(), parts, part + 1) - partBegin(primitives.size(), parts, part));
    if (trianglePlacer)
        for (int part = 0; part < parts; ++part)
            partTriangles[static_cast<size_t>(part)].reserve(partBegin(primitives.size(), parts, part + 1) -
                                                             partBegin(primitives.size(), parts, part));
    runParts(parts, [&](int part) {
        const size_t end = partBegin(primitives.size(), parts, part + 1);
        std::vector<PlaneGrid::Entry>& out = partEntries[static_cast<size_t>(part)];
        TrianglePlacer::Cache cache;
        for (size_t i = partBegin(primitives.size(), parts, part); i < end; ++i)
            placeEntry(static_cast<uint32_t>(i), out, partTriangles[static_cast<size_t>(part)], cache);
    });
    // A part's triangle indices count from its own first.
    grid->triangles = std::move(partTriangles[0]);
    for (int part = 1; part < parts; ++part) {
        const uint32_t offset = static_cast<uint32_t>(grid->triangles.size());
        if (offset > 0)
            for (PlaneGrid::Entry& e : partEntries[static_cast<size_t>(part)])
                if (e.triangle != PlaneGrid::kNoTriangle) e.triangle += offset;
        grid->triangles.insert(grid->triangles.end(), partTriangles[static_cast<size_t>(part)].begin(),
                               partTriangles[static_cast<size_t>(part)].end());
        releaseMemory(partTriangles[static_cast<size_t>(part)]);
    }
    grid->triangles.shrink_to_fit();
    if (trianglePlacer) grid->corners = trianglePlacer->takeCorners();
    EntryRuns placed;
    for (const auto& part : partEntries) placed.emplace_back(part.data(), part.size());
    const size_t placedCount = countOf(placed);
    // Spheres with the same centre, where the grid has an exact frame, are left out but for
    // the one that shows (hideInnerConcentricSpheres), from the entries nearest first; those
    // are sorted so only where some may be: a large scene's entries are checked in the order
    // of their cells (mayHideConcentric), which they are stored in anyway, and a small one's
    // are sorted.
    std::vector<char> partInOrder(placed.size());
    eachRun(placed, [&](size_t r, std::span<const PlaneGrid::Entry> run) {
        partInOrder[r] = std::is_sorted(run.begin(), run.end(), [&](const auto& a, const auto& b) {
            return primitives[a.primitive].order < primitives[b.primitive].order;
        });
    });
    bool depthFirst = std::all_of(partInOrder.begin(), partInOrder.end(), [](char inOrder) { return inOrder != 0; });
    for (size_t r = 0, last = 0; r < placed.size() && depthFirst; ++r) {
        if (placed[r].empty()) continue;
        if (r > last && !placed[last].empty() &&
            primitives[placed[r].front().primitive].order < primitives[placed[last].back().primitive].order)
            depthFirst = false;
        last = r;
    }
    // A grid of triangles alone, in depth-first order, keeps them in primitive order (a mesh's
    // is already one of neighbours); other large grids store the discs by their centres'
    // cells, small ones nearest first.
    const bool meshOrder = depthFirst && grid->spheres.empty();
    bool nearestFirst = false;
    Spans spanned = layOut(*grid, placed, view);
    std::vector<PlaneGrid::Entry> entries;
    // (Where the lists cannot all be whole, fillCells takes the discs nearest first, and they
    // are stored by cell after it, as they always were.)
    auto byCells = [&](size_t count) {
        const size_t cells = static_cast<size_t>(grid->nu) * static_cast<size_t>(grid->nv);
        return !meshOrder && count >= 4096 && cells > 1 && spanned.cells <= listingBudget(count, cells);
    };
    bool stored = byCells(placedCount);
    if (stored) {
        entries = storeByCentreCell(*grid, partEntries);
    } else {
        entries = std::move(partEntries[0]);
        for (size_t part = 1; part < partEntries.size(); ++part) {
            entries.insert(entries.end(), partEntries[part].begin(), partEntries[part].end());
            releaseMemory(partEntries[part]);
        }
    }
    releaseMemory(placed);
    if (grid->exactFrame && !grid->spheres.empty() &&
        (!stored || mayHideConcentric(primitives, *grid, entries))) {
        sortNearestFirst(entries, primitives, depthFirst);
        nearestFirst = true;
        const size_t before = entries.size();
        hideInnerConcentricSpheres(primitives, *grid, entries);
        if (entries.size() != before) spanned = layOut(*grid, runsOf(entries), view);
        stored = byCells(entries.size());
        if (stored) storeByCentreCell(*grid, entries);
        nearestFirst = !stored;
    }
    if (!stored && !meshOrder && !nearestFirst) {
        sortNearestFirst(entries, primitives, depthFirst);
        nearestFirst = true;
        if (!grid->triangles.empty()) spanned = layOut(*grid, runsOf(entries), view);  // (it samples the discs in order)
    }
    // Hidden discs may be left out only where every decision is the exact one (the exact
    // method, rays that can be rebuilt exactly, spheres, whose exact depths compareDepths
    // knows) and the nearer root is all that counts (tmin = -infinity, which
    // Group::intersect checks per ray); and not in the one cell of a degenerate layout.
    const bool exactDecisions =
        grid->invCell != 0 && grid->exactKernel && context.exactSource &&
        std::all_of(primitives.begin(), primitives.end(), [](const FlatPrimitive& p) { return p.sphere(); });
    const size_t discCount = entries.size();
    const size_t cells = static_cast<size_t>(grid->nu) * static_cast<size_t>(grid->nv);
    // A disc's place in a list: nearest first, equal depths in depth-first order.
    auto keyOf = [&](uint32_t j) {
        const PlaneGrid::Entry& e = entries[j];
        return ListKey{e.tNear, depthFirst ? e.primitive : primitives[e.primitive].order};
    };
    if (spanned.cells <= listingBudget(discCount, cells) &&
        fillWholeLists(*grid, entries, !exactDecisions, grid->triangles.empty() ? kMaxPerCell : kMaxPerMeshCell, keyOf)) {
        finish(*grid, std::move(entries), discCount, nearestFirst, !meshOrder);
        return grid;
    }
    // Some list must leave out hidden discs, or the lists would pass the budget: filled one
    // disc at a time, nearest first.
    if (!nearestFirst) sortNearestFirst(entries, primitives, depthFirst);
    fillCells(*grid, entries, exactDecisions);
    finish(*grid, std::move(entries), discCount, true, true);
    return grid;
}

}  // namespace rt
