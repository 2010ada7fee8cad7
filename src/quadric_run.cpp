#include "raytracer/quadric_run.h"

#include "raytracer/cone.h"
#include "raytracer/cylinder.h"
#include "raytracer/plain_block_cursor.h"
#include "raytracer/plain_run.h"

namespace rt {

std::optional<PlainQuadricBlock> readPlainQuadricBlock(std::string_view text, size_t offset) {
    PlainQuadricBlock block;
    block.cone = text.substr(offset, 4) == "Cone";
    std::optional<plain_block::Cursor> c = plain_block::openBlock(text, offset, block.cone ? "Cone" : "Cylinder");
    if (!c) return std::nullopt;
    WrittenQuadric& n = block.numbers;
    auto vector = [&](std::string_view word, SceneVec3& v) {
        return c->word(word) && c->spaces() && c->number(v.x) && c->spaces() && c->number(v.y) && c->spaces() &&
               c->number(v.z) && c->spaces();
    };
    if (!vector("base", n.base) || !vector(block.cone ? "apex" : "top", n.end) || !c->word("radius") ||
        !c->spaces() || !c->number(n.radius) || !(n.radius.value > 0) || !c->atClose())
        return std::nullopt;
    // Equal doubles of shortest decimals are equal numbers: the rules say that base equals end.
    if (n.base.x.value == n.end.x.value && n.base.y.value == n.end.y.value && n.base.z.value == n.end.z.value)
        return std::nullopt;
    block.end = c->endIn(text);
    return block;
}

namespace {

// The plain Cylinder or Cone block at at, added to run: its end, or npos if there is none.
size_t readQuadricItem(QuadricRun& run, std::string_view text, size_t at) {
    if (!plain_run::wordAt(text, at, "Cylinder") && !plain_run::wordAt(text, at, "Cone")) return std::string_view::npos;
    const auto block = readPlainQuadricBlock(text, at);
    if (!block) return std::string_view::npos;
    constexpr CappedQuadric::ShortestDecimals plain;
    const QuadricGeometry geometry = geometryOf(block->numbers);
    std::unique_ptr<CappedQuadric> solid;
    if (block->cone)
        solid = std::make_unique<Cone>(geometry, nullptr, plain);
    else
        solid = std::make_unique<Cylinder>(geometry, nullptr, plain);
    run.solids.push_back({std::move(solid), run.material, at});
    return block->end;
}

}  // namespace

QuadricRunParts readQuadricRunInParts(std::string_view text, size_t from, size_t materialCount) {
    QuadricRunParts result;
    plain_run::readRunInParts(
        result.starts, result.runs, text, from, materialCount, {"Cylinder", "Cone"},
        // Room for a solid every 100 bytes (a line of a large scene is about that). The solids
        // themselves are made on the parts' threads: they stay for the scene's life.
        [](QuadricRun& run, size_t bytes) { run.solids.reserve(bytes / 100 + 16); },
        [&](QuadricRun& run, size_t at) { return readQuadricItem(run, text, at); });
    return result;
}

}  // namespace rt
