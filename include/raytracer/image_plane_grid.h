#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "raytracer/accelerator.h"
#include "raytracer/flat_primitive.h"
#include "raytracer/plane_grid.h"
#include "raytracer/ray.h"

namespace rt {

// The image-plane grid (plane_grid.h) as an accelerator: for the parallel rays of one context,
// each bounded primitive is a disc in the plane of the ray origins (a sphere its own, any
// other primitive the disc around its bounding box), listed per cell nearest first.
class ImagePlaneGrid final : public Accelerator {
public:
    // For the parallel rays of context (context.parallel set); primitives must outlive it.
    ImagePlaneGrid(const FlatPrimitives& primitives, const RayContext& context)
        : m_primitives(primitives), m_grid(buildPlaneGrid(primitives.list, context)) {}

    // A ray of the context it was built for, within the view (a screen point outside
    // (0,0)..(1,1) goes elsewhere), and with no tmin where the lists hold for none.
    bool accepts(const Ray& r, float tmin) const override {
        const PlaneGrid& grid = *m_grid;
        return grid.contextId == r.context().id && std::fabs(r.planeU()) <= grid.rayLimit &&
               std::fabs(r.planeV()) <= grid.rayLimit && (noTMin(tmin) || !grid.leavesOutHidden);
    }
    const DepthOrigin* depthOrigin() const override { return m_grid->origin.get(); }
    bool intersect(const Ray& ray, Hit& h, float tmin) const override;

    const PlaneGrid& grid() const { return *m_grid; }

private:
    static bool noTMin(float tmin) { return tmin == -std::numeric_limits<float>::infinity(); }

    const FlatPrimitives& m_primitives;
    std::unique_ptr<PlaneGrid> m_grid;
};

}  // namespace rt
