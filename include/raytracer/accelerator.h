#pragma once

namespace rt {

class DepthOrigin;
class Hit;
class Ray;

// An acceleration structure over a group's flat primitives (FlatPrimitives, flat_primitive.h),
// built once, then read by any number of threads. It places the bounded primitives only;
// those that reach to infinity (planes) are in their own list, which every ray tests after
// the structure's walk (ties still go to the earlier primitive). Two exist: the BVH (bvh.h), for rays of any
// direction, and the image-plane grid (image_plane_grid.h), for the parallel rays of one
// context; Group picks, builds (lazily, once) and calls them.
class Accelerator {
public:
    virtual ~Accelerator() = default;
    // Whether it decides this ray (one of the rays it was built for).
    virtual bool accepts(const Ray& ray, float tmin) const = 0;
    // The depth origin its hits are measured from (null: t itself).
    virtual const DepthOrigin* depthOrigin() const = 0;
    // The nearest hit among all the primitives, recorded in h if strictly nearer than h's (as
    // Object3D::intersect), for a ray it accepts; returns whether h changed.
    virtual bool intersect(const Ray& ray, Hit& h, float tmin) const = 0;
};

}  // namespace rt
