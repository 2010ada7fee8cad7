#include "raytracer/plain_sphere_block.h"

#include "raytracer/plain_block_cursor.h"

namespace rt {

using plain_block::Cursor;

std::optional<PlainSphereBlock> readPlainSphereBlock(std::string_view text, size_t offset) {
    std::optional<Cursor> c = plain_block::openBlock(text, offset, "Sphere");
    if (!c) return std::nullopt;
    PlainSphereBlock block;
    if (!c->word("center")) return std::nullopt;
    for (SceneNumber& x : block.center)
        if (!c->spaces() || !c->number(x)) return std::nullopt;
    if (!c->spaces() || !c->word("radius") || !c->spaces() || !c->number(block.radius) || !(block.radius.value > 0))
        return std::nullopt;
    if (!c->atClose()) return std::nullopt;
    block.end = c->endIn(text);
    return block;
}

}  // namespace rt
