// The Embree baseline's world path (embree_world.h).
//
// How each primitive is given to Embree (the defaults measured fastest; bench/README.md,
// "The Embree baseline on the new paths", has the figures):
//   - Meshes: Embree's own RTC_GEOMETRY_TYPE_TRIANGLE, float vertices, shared indices.
//   - Spheres: one user geometry (`-geometry user`), an intersector for rays of any
//     direction that first moves the origin to the ray's closest approach to the centre,
//     so r^2 - |p|^2 does not cancel; `-geometry sphere-point` is Embree's own.
//   - Cylinders and cones: one user geometry of closed capped cones (a cylinder is one
//     with equal radii), `-quadrics user`; `-quadrics tessellate` gives Embree triangles
//     instead (`-segments K` around), which is not the same image (facets).
//   - Spheres in Transforms: `-transforms flatten`, one user geometry of all of them,
//     each primitive moving the ray by its group's inverse itself, with the ellipsoid's
//     world-space box (measured faster: one BVH, no instance levels to enter);
//     `-transforms instance`, one Embree scene per group of spheres under one composed
//     matrix, instanced with it (Embree moves the ray into the group's space).
//   - User-geometry records in Morton order of their centres (`-order morton`), as the
//     sphere path does.
// Every record is relative to the camera centre. The orthographic camera's tmin of
// minus infinity is emulated as in embree_baseline.cpp: origins moved back by a shift
// that puts the whole scene in front. The depth of the primitive found is worked out
// again in double from the double records (what a float64 renderer would give).

#include "embree_world.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include <sys/resource.h>

#include "embree_tga_stream.h"
#include "embree_sphere_order.h"
#include "embree_world_scene.h"

namespace embree_world {

namespace {

using embree_baseline::TgaStream;

[[noreturn]] void fail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double cpuMs() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

// Intersection kernels, one per primitive, in float (Embree's) or double (the depth).

template <typename T>
struct V3 {
    T x, y, z;
};
template <typename T> inline V3<T> operator-(V3<T> a, V3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <typename T> inline V3<T> operator+(V3<T> a, V3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <typename T> inline V3<T> operator*(V3<T> a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T> inline T dot(V3<T> a, V3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

constexpr double kInf = std::numeric_limits<double>::infinity();

// The nearest t in [tnear, tfar) at which o + t d meets the sphere, or tfar. The
// origin is first moved to the closest approach, t0, so the discriminant does not
// cancel.
template <typename T>
inline T sphereHit(V3<T> o, V3<T> d, V3<T> c, T r, T tnear, T tfar) {
    const T a = dot(d, d);
    const T t0 = dot(c - o, d) / a;
    const V3<T> p = o + d * t0 - c;
    const T disc = (r * r - dot(p, p)) / a;
    const T s = std::sqrt(std::max(disc, T(0)));
    const T t1 = t0 - s, t2 = t0 + s;
    const T t = t1 >= tnear ? t1 : t2;
    return (disc >= T(0) && t >= tnear && t < tfar) ? t : tfar;
}

// A closed capped cone (cylinder when r1 == r0): side and both discs.
template <typename T>
inline T cappedConeHit(V3<T> o, V3<T> d, V3<T> base, V3<T> axis, T h, T r0, T r1, T tnear, T tfar) {
    const T a2 = dot(d, d);
    const V3<T> mid = base + axis * (h * T(0.5));
    const T t0 = dot(mid - o, d) / a2;
    const V3<T> w = o + d * t0 - base;
    const T wa = dot(w, axis), da = dot(d, axis);
    const V3<T> wp = w - axis * wa, dp = d - axis * da;
    T best = tfar;
    auto take = [&](T t) {
        const T tw = t + t0;
        if (tw >= tnear && tw < best) best = tw;
    };
    const T k = (r1 - r0) / h;
    const T rw = r0 + k * wa;
    const T A = dot(dp, dp) - k * k * da * da;
    const T B = dot(wp, dp) - k * da * rw;
    const T C = dot(wp, wp) - rw * rw;
    const T disc = B * B - A * C;
    if (A != T(0) && disc >= T(0)) {
        const T s = std::sqrt(disc);
        for (T t : {(-B - s) / A, (-B + s) / A}) {
            const T at = wa + t * da;
            if (at >= T(0) && at <= h) take(t);
        }
    }
    if (da != T(0)) {
        const T tb = -wa / da;
        const V3<T> qb = wp + dp * tb;
        if (dot(qb, qb) <= r0 * r0) take(tb);
        if (r1 > T(0)) {
            const T tt = (h - wa) / da;
            const V3<T> qt = wp + dp * tt;
            if (dot(qt, qt) <= r1 * r1) take(tt);
        }
    }
    return best;
}

// Records the kernels read, in float.
struct FSphere {
    float x, y, z, r;
};
struct FCone {
    float bx, by, bz, ax, ay, az, h, r0, r1;
};
struct FAffine {
    float m[12];
};

template <typename T>
inline V3<T> apply(const float* m, V3<T> p, bool point) {
    const T w = point ? T(1) : T(0);
    return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3] * w, m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7] * w,
            m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11] * w};
}

// User geometries: what each callback sees.
struct UserData {
    const FSphere* spheres = nullptr;     // world or object spheres
    const FCone* cones = nullptr;
    const FAffine* affines = nullptr;     // flatten: per group, world -> object
    const uint32_t* sphereGroup = nullptr;  // flatten: each sphere's group
    const FAffine* toWorld = nullptr;     // flatten: per group, object -> world
};

// One template for every packet width; N is a compile-time constant for 16, 8, 4 and 1.
template <unsigned N, typename Hit>
inline void userIntersect(const RTCIntersectFunctionNArguments* args, Hit hitOf) {
    const unsigned n = N ? N : args->N;
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
    const unsigned inst = args->context->instID[0];
    for (unsigned k = 0; k < n; ++k) {
        if (!args->valid[k]) continue;
        const V3<float> o{RTCRayN_org_x(ray, n, k), RTCRayN_org_y(ray, n, k), RTCRayN_org_z(ray, n, k)};
        const V3<float> d{RTCRayN_dir_x(ray, n, k), RTCRayN_dir_y(ray, n, k), RTCRayN_dir_z(ray, n, k)};
        float& tfar = RTCRayN_tfar(ray, n, k);
        const float t = hitOf(o, d, RTCRayN_tnear(ray, n, k), tfar);
        if (t < tfar) {
            tfar = t;
            RTCHitN_primID(hit, n, k) = args->primID;
            RTCHitN_geomID(hit, n, k) = args->geomID;
            RTCHitN_instID(hit, n, k, 0) = inst;
        }
    }
}

template <typename Hit>
inline void dispatch(const RTCIntersectFunctionNArguments* args, Hit hitOf) {
    switch (args->N) {
        case 16: userIntersect<16>(args, hitOf); break;
        case 8: userIntersect<8>(args, hitOf); break;
        case 4: userIntersect<4>(args, hitOf); break;
        case 1: userIntersect<1>(args, hitOf); break;
        default: userIntersect<0>(args, hitOf); break;
    }
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
    const FSphere s = static_cast<const UserData*>(args->geometryUserPtr)->spheres[args->primID];
    dispatch(args, [&](V3<float> o, V3<float> d, float tn, float tf) {
        return sphereHit<float>(o, d, {s.x, s.y, s.z}, s.r, tn, tf);
    });
}

void sphereBounds(const RTCBoundsFunctionArguments* args) {
    const FSphere s = static_cast<const UserData*>(args->geometryUserPtr)->spheres[args->primID];
    *args->bounds_o = {s.x - s.r, s.y - s.r, s.z - s.r, 0, s.x + s.r, s.y + s.r, s.z + s.r, 0};
}

void flatSphereIntersect(const RTCIntersectFunctionNArguments* args) {
    const UserData& u = *static_cast<const UserData*>(args->geometryUserPtr);
    const FSphere s = u.spheres[args->primID];
    const float* m = u.affines[u.sphereGroup[args->primID]].m;
    dispatch(args, [&](V3<float> o, V3<float> d, float tn, float tf) {
        return sphereHit<float>(apply(m, o, true), apply(m, d, false), {s.x, s.y, s.z}, s.r, tn, tf);
    });
}

// The box of an ellipsoid M (sphere): centre M c, half extent r |row i of M's 3x3|.
void flatSphereBounds(const RTCBoundsFunctionArguments* args) {
    const UserData& u = *static_cast<const UserData*>(args->geometryUserPtr);
    const FSphere s = u.spheres[args->primID];
    const float* m = u.toWorld[u.sphereGroup[args->primID]].m;
    const V3<float> c = apply(m, V3<float>{s.x, s.y, s.z}, true);
    float e[3];
    for (int i = 0; i < 3; ++i)
        e[i] = s.r * std::sqrt(m[i * 4] * m[i * 4] + m[i * 4 + 1] * m[i * 4 + 1] + m[i * 4 + 2] * m[i * 4 + 2]) * 1.0001f;
    *args->bounds_o = {c.x - e[0], c.y - e[1], c.z - e[2], 0, c.x + e[0], c.y + e[1], c.z + e[2], 0};
}

void coneIntersect(const RTCIntersectFunctionNArguments* args) {
    const FCone c = static_cast<const UserData*>(args->geometryUserPtr)->cones[args->primID];
    dispatch(args, [&](V3<float> o, V3<float> d, float tn, float tf) {
        return cappedConeHit<float>(o, d, {c.bx, c.by, c.bz}, {c.ax, c.ay, c.az}, c.h, c.r0, c.r1, tn, tf);
    });
}

// The box of the two discs: a disc of radius r about unit axis a reaches r sqrt(1 - a_i^2)
// along axis i.
void coneBounds(const RTCBoundsFunctionArguments* args) {
    const FCone c = static_cast<const UserData*>(args->geometryUserPtr)->cones[args->primID];
    const float a[3] = {c.ax, c.ay, c.az}, b[3] = {c.bx, c.by, c.bz};
    float lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
        const float f = std::sqrt(std::max(0.0f, 1.0f - a[i] * a[i])) * 1.0001f;
        const float top = b[i] + a[i] * c.h;
        lo[i] = std::min(b[i] - c.r0 * f, top - c.r1 * f);
        hi[i] = std::max(b[i] + c.r0 * f, top + c.r1 * f);
    }
    *args->bounds_o = {lo[0], lo[1], lo[2], 0, hi[0], hi[1], hi[2], 0};
}

void noOcclusion(const RTCOccludedFunctionNArguments*) {}

// Morton order

// The permutation that puts the points in Morton order of their positions.
std::vector<uint32_t> mortonOrder(const std::vector<V3<double>>& p) {
    V3<double> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
    for (const auto& q : p) {
        lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
        hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
    const double ext = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-300});
    std::vector<uint64_t> keyed(p.size());
    tbb::parallel_for(size_t(0), p.size(), [&](size_t i) {
        auto cell = [&](double v, double l) { return static_cast<uint32_t>(std::min(1023.0, (v - l) / ext * 1024)); };
        const uint32_t code = embree_baseline::spreadBits(cell(p[i].x, lo.x)) | embree_baseline::spreadBits(cell(p[i].y, lo.y)) << 1 |
                              embree_baseline::spreadBits(cell(p[i].z, lo.z)) << 2;
        keyed[i] = uint64_t(code) << 32 | i;
    });
    tbb::parallel_sort(keyed.begin(), keyed.end());
    std::vector<uint32_t> order(p.size());
    for (size_t i = 0; i < p.size(); ++i) order[i] = static_cast<uint32_t>(keyed[i]);
    return order;
}

template <typename X>
void permute(std::vector<X>& v, const std::vector<uint32_t>& order) {
    std::vector<X> out(v.size());
    for (size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
    v.swap(out);
}

// The Embree scene

enum class Kind : uint8_t { Sphere, Cone, Mesh, TessellatedCone, FlatTransformed, Instance };

struct GeomInfo {
    Kind kind;
    uint32_t index;  // the mesh, or the group of an instance
};

struct World {
    WorldScene scene;
    std::vector<FSphere> fSpheres, fObjectSpheres;
    std::vector<FCone> fCones;
    std::vector<FAffine> toObject, toWorld;
    std::vector<uint32_t> sphereGroup;  // flatten: each object sphere's group
    std::vector<uint32_t> tessCone;     // tessellated: each triangle's cone
    UserData sphereData, coneData, flatData;
    std::vector<std::unique_ptr<UserData>> groupData;
    std::vector<GeomInfo> geoms;        // by geomID in the top scene
    std::vector<int> instanceGroup;     // by geomID: the group of an instance, -1
};

FAffine toFloat(const double* m) {
    FAffine f;
    for (int i = 0; i < 12; ++i) f.m[i] = static_cast<float>(m[i]);
    return f;
}

unsigned attach(RTCScene scene, RTCGeometry g, RTCBuildQuality q) {
    rtcSetGeometryBuildQuality(g, q);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    return id;
}

void addGeom(World& w, unsigned id, GeomInfo info) {
    if (w.geoms.size() <= id) w.geoms.resize(id + 1);
    w.geoms[id] = info;
}

RTCGeometry userGeometry(RTCDevice dev, size_t count, UserData* data, RTCBoundsFunction b, RTCIntersectFunctionN f) {
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(count));
    rtcSetGeometryUserData(g, data);
    rtcSetGeometryBoundsFunction(g, b, nullptr);
    rtcSetGeometryIntersectFunction(g, f);
    rtcSetGeometryOccludedFunction(g, noOcclusion);
    return g;
}

// A cylinder or cone as triangles: `seg` quads (cylinder) or triangles (cone) around, and
// the cap fans.
void tessellate(const CappedCone& c, int seg, std::vector<float>& v, std::vector<uint32_t>& idx) {
    const V3<double> a{c.axis.x, c.axis.y, c.axis.z};
    V3<double> u = std::fabs(a.x) < 0.9 ? V3<double>{1, 0, 0} : V3<double>{0, 1, 0};
    u = u - a * dot(u, a);
    u = u * (1 / std::sqrt(dot(u, u)));
    const V3<double> w{a.y * u.z - a.z * u.y, a.z * u.x - a.x * u.z, a.x * u.y - a.y * u.x};
    const V3<double> b{c.base.x, c.base.y, c.base.z}, top = b + a * c.height;
    const uint32_t first = static_cast<uint32_t>(v.size() / 3);
    auto put = [&](V3<double> p) {
        v.push_back(float(p.x));
        v.push_back(float(p.y));
        v.push_back(float(p.z));
    };
    put(b);
    put(top);
    for (int k = 0; k < seg; ++k) {
        const double ang = 2 * M_PI * k / seg;
        const V3<double> r = u * std::cos(ang) + w * std::sin(ang);
        put(b + r * c.r0);
        if (c.r1 > 0) put(top + r * c.r1);
    }
    const uint32_t per = c.r1 > 0 ? 2 : 1;
    for (int k = 0; k < seg; ++k) {
        const uint32_t k1 = (k + 1) % seg;
        const uint32_t b0 = first + 2 + k * per, b1 = first + 2 + k1 * per;
        idx.insert(idx.end(), {first, b1, b0});  // base cap
        if (per == 2) {
            idx.insert(idx.end(), {b0, b1, b1 + 1, b0, b1 + 1, b0 + 1, first + 1, b0 + 1, b1 + 1});
        } else {
            idx.insert(idx.end(), {b0, b1, first + 1});
        }
    }
}

RTCScene build(RTCDevice dev, World& w, const WorldOptions& opt) {
    WorldScene& s = w.scene;
    RTCScene top = rtcNewScene(dev);
    rtcSetSceneBuildQuality(top, opt.quality);
    // Spheres
    if (!s.spheres.empty()) {
        if (opt.sort) {
            std::vector<V3<double>> c(s.spheres.size());
            for (size_t i = 0; i < c.size(); ++i) c[i] = {s.spheres[i].x, s.spheres[i].y, s.spheres[i].z};
            const auto order = mortonOrder(c);
            permute(s.spheres, order);
            permute(s.sphereMaterial, order);
        }
        w.fSpheres.resize(s.spheres.size());
        for (size_t i = 0; i < s.spheres.size(); ++i)
            w.fSpheres[i] = {float(s.spheres[i].x), float(s.spheres[i].y), float(s.spheres[i].z), float(s.spheres[i].r)};
        RTCGeometry g;
        if (opt.spheres == SphereGeometry::User) {
            w.sphereData.spheres = w.fSpheres.data();
            g = userGeometry(dev, w.fSpheres.size(), &w.sphereData, sphereBounds, sphereIntersect);
        } else {
            g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, w.fSpheres.data(), 0,
                                       sizeof(FSphere), w.fSpheres.size());
        }
        addGeom(w, attach(top, g, opt.quality), {Kind::Sphere, 0});
    }
    // Cylinders and cones
    if (!s.cones.empty()) {
        if (opt.sort) {
            std::vector<V3<double>> c(s.cones.size());
            for (size_t i = 0; i < c.size(); ++i) c[i] = {s.cones[i].base.x, s.cones[i].base.y, s.cones[i].base.z};
            const auto order = mortonOrder(c);
            permute(s.cones, order);
            permute(s.coneMaterial, order);
        }
        if (opt.quadrics == QuadricMode::User) {
            w.fCones.resize(s.cones.size());
            for (size_t i = 0; i < s.cones.size(); ++i) {
                const CappedCone& c = s.cones[i];
                w.fCones[i] = {float(c.base.x), float(c.base.y), float(c.base.z), float(c.axis.x), float(c.axis.y),
                               float(c.axis.z), float(c.height), float(c.r0), float(c.r1)};
            }
            w.coneData.cones = w.fCones.data();
            RTCGeometry g = userGeometry(dev, w.fCones.size(), &w.coneData, coneBounds, coneIntersect);
            addGeom(w, attach(top, g, opt.quality), {Kind::Cone, 0});
        } else {
            std::vector<float> v;
            std::vector<uint32_t> idx;
            for (size_t i = 0; i < s.cones.size(); ++i) {
                const size_t before = idx.size() / 3;
                tessellate(s.cones[i], opt.segments, v, idx);
                w.tessCone.resize(idx.size() / 3, static_cast<uint32_t>(i));
                (void)before;
            }
            RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
            float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                    12, v.size() / 3));
            std::copy(v.begin(), v.end(), vb);
            uint32_t* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                          12, idx.size() / 3));
            std::copy(idx.begin(), idx.end(), ib);
            addGeom(w, attach(top, g, opt.quality), {Kind::TessellatedCone, 0});
        }
    }
    // Meshes: Embree's triangles
    for (size_t m = 0; m < s.meshes.size(); ++m) {
        const Mesh& mesh = s.meshes[m];
        RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
        const size_t nv = mesh.vertices.size() / 3;
        float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, nv));
        tbb::parallel_for(size_t(0), mesh.vertices.size(), [&](size_t i) { vb[i] = float(mesh.vertices[i]); });
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0, 12,
                                   mesh.indices.size() / 3);
        addGeom(w, attach(top, g, opt.quality), {Kind::Mesh, static_cast<uint32_t>(m)});
    }
    // Spheres in Transforms
    if (!s.groups.empty()) {
        w.fObjectSpheres.resize(s.objectSpheres.size());
        for (size_t i = 0; i < s.objectSpheres.size(); ++i) {
            const Sphere& o = s.objectSpheres[i];
            w.fObjectSpheres[i] = {float(o.x), float(o.y), float(o.z), float(o.r)};
        }
        for (const TransformedGroup& g : s.groups) {
            w.toObject.push_back(toFloat(g.toObject));
            w.toWorld.push_back(toFloat(g.toWorld));
        }
        if (opt.transforms == TransformMode::Flatten) {
            w.sphereGroup.resize(s.objectSpheres.size());
            for (size_t k = 0; k < s.groups.size(); ++k)
                std::fill_n(w.sphereGroup.begin() + s.groups[k].first, s.groups[k].count, static_cast<uint32_t>(k));
            w.flatData = {w.fObjectSpheres.data(), nullptr, w.toObject.data(), w.sphereGroup.data(), w.toWorld.data()};
            RTCGeometry g = userGeometry(dev, w.fObjectSpheres.size(), &w.flatData, flatSphereBounds, flatSphereIntersect);
            addGeom(w, attach(top, g, opt.quality), {Kind::FlatTransformed, 0});
        } else {
            for (size_t k = 0; k < s.groups.size(); ++k) {
                const TransformedGroup& tg = s.groups[k];
                auto data = std::make_unique<UserData>();
                data->spheres = w.fObjectSpheres.data() + tg.first;
                RTCScene child = rtcNewScene(dev);
                rtcSetSceneBuildQuality(child, opt.quality);
                attach(child, userGeometry(dev, tg.count, data.get(), sphereBounds, sphereIntersect), opt.quality);
                rtcCommitScene(child);
                RTCGeometry inst = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
                rtcSetGeometryInstancedScene(inst, child);
                rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, w.toWorld[k].m);
                rtcReleaseScene(child);  // the instance holds it
                addGeom(w, attach(top, inst, opt.quality), {Kind::Instance, static_cast<uint32_t>(k)});
                w.groupData.push_back(std::move(data));
            }
        }
    }
    rtcCommitScene(top);
    return top;
}

// Rendering

struct Ray {
    V3<double> o, d;
};

class Renderer {
public:
    static constexpr int kBandRows = 16;

    Renderer(const World& w, const WorldOptions& opt, RTCScene rtc, double shift)
        : m_w(w), m_opt(opt), m_rtc(rtc), m_shift(shift) {
        const int W = opt.width, H = opt.height, S = std::max(W, H);
        m_x.resize(W);
        m_y.resize(H);
        for (int i = 0; i < W; ++i) m_x[i] = (i + 0.5 + (S - W) / 2.0) / S;
        for (int row = 0; row < H; ++row) m_y[row] = ((H - 1 - row) + 0.5 + (S - H) / 2.0) / S;
        m_depthScale = 255.0 / (opt.dmax - opt.dmin);
        if (!opt.output.empty()) m_color = std::make_unique<TgaStream>(opt.output, W, H);
        if (!opt.depthOutput.empty()) m_depth = std::make_unique<TgaStream>(opt.depthOutput, W, H);
    }

    void run() {
        const int bands = (m_opt.height + kBandRows - 1) / kBandRows;
        tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& r) {
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            std::vector<uint8_t> color(size_t(m_opt.width) * kBandRows * 3), depth(color.size());
            for (int b = r.begin(); b != r.end(); ++b) renderBand(color.data(), depth.data(), b * kBandRows);
        });
    }

    void close() {
        if (m_color) m_color->close();
        if (m_depth) m_depth->close();
    }

private:
    // The camera's ray through pixel column i, image row `row` (from the top), in double,
    // relative to the camera centre; the orthographic camera's t counts from the image plane.
    Ray ray(int i, int row) const {
        const WorldCamera& c = m_w.scene.camera;
        const double x = m_x[i], y = m_y[row];
        const V3<double> h{c.horizontal.x, c.horizontal.y, c.horizontal.z}, u{c.up.x, c.up.y, c.up.z},
            d{c.direction.x, c.direction.y, c.direction.z};
        if (c.kind == CameraKind::Orthographic) return {h * ((x - 0.5) * c.size) + u * ((y - 0.5) * c.size), d};
        V3<double> dir = d + h * ((2 * x - 1) * c.tanHalfAngle) + u * ((2 * y - 1) * c.tanHalfAngle);
        dir = dir * (1 / std::sqrt(dot(dir, dir)));
        return {{0, 0, 0}, dir};
    }

    // The hit's t worked out again in double, or `fallback` if the double test misses.
    double depthOf(const Ray& r, unsigned geomID, unsigned primID, unsigned instID, double fallback) const {
        const WorldScene& s = m_w.scene;
        const double tnear = s.camera.kind == CameraKind::Orthographic ? -kInf : 0.0;
        double t = kInf;
        if (instID != RTC_INVALID_GEOMETRY_ID) {
            const TransformedGroup& g = s.groups[m_w.geoms[instID].index];
            t = transformedSphereDepth(r, g, s.objectSpheres[g.first + primID], tnear);
        } else {
            const GeomInfo& gi = m_w.geoms[geomID];
            switch (gi.kind) {
                case Kind::Sphere: {
                    const Sphere& q = s.spheres[primID];
                    t = sphereHit<double>(r.o, r.d, {q.x, q.y, q.z}, q.r, tnear, kInf);
                    break;
                }
                case Kind::Cone:
                case Kind::TessellatedCone: {
                    const CappedCone& c = s.cones[gi.kind == Kind::Cone ? primID : m_w.tessCone[primID]];
                    t = cappedConeHit<double>(r.o, r.d, {c.base.x, c.base.y, c.base.z}, {c.axis.x, c.axis.y, c.axis.z},
                                              c.height, c.r0, c.r1, tnear, kInf);
                    break;
                }
                case Kind::Mesh: {
                    // The plane of the triangle: defined even where the double edge tests
                    // would disagree with Embree's float ones.
                    const Mesh& m = s.meshes[gi.index];
                    const double* v = m.vertices.data();
                    const uint32_t* f = m.indices.data() + 3 * size_t(primID);
                    const V3<double> a{v[3 * f[0]], v[3 * f[0] + 1], v[3 * f[0] + 2]};
                    const V3<double> b{v[3 * f[1]], v[3 * f[1] + 1], v[3 * f[1] + 2]};
                    const V3<double> c{v[3 * f[2]], v[3 * f[2] + 1], v[3 * f[2] + 2]};
                    const V3<double> e1 = b - a, e2 = c - a;
                    const V3<double> n{e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
                    t = dot(a - r.o, n) / dot(r.d, n);
                    break;
                }
                case Kind::FlatTransformed: {
                    const TransformedGroup& g = s.groups[m_w.sphereGroup[primID]];
                    t = transformedSphereDepth(r, g, s.objectSpheres[primID], tnear);
                    break;
                }
                case Kind::Instance: break;
            }
        }
        return std::isfinite(t) ? t : fallback;
    }

    static double transformedSphereDepth(const Ray& r, const TransformedGroup& g, const Sphere& q, double tnear) {
        const double* m = g.toObject;
        const V3<double> o{m[0] * r.o.x + m[1] * r.o.y + m[2] * r.o.z + m[3], m[4] * r.o.x + m[5] * r.o.y + m[6] * r.o.z + m[7],
                           m[8] * r.o.x + m[9] * r.o.y + m[10] * r.o.z + m[11]};
        const V3<double> d{m[0] * r.d.x + m[1] * r.d.y + m[2] * r.d.z, m[4] * r.d.x + m[5] * r.d.y + m[6] * r.d.z,
                           m[8] * r.d.x + m[9] * r.d.y + m[10] * r.d.z};
        return sphereHit<double>(o, d, {q.x, q.y, q.z}, q.r, tnear, kInf);
    }

    uint32_t materialOf(unsigned geomID, unsigned primID, unsigned instID) const {
        const WorldScene& s = m_w.scene;
        if (instID != RTC_INVALID_GEOMETRY_ID) return s.objectSphereMaterial[s.groups[m_w.geoms[instID].index].first + primID];
        const GeomInfo& gi = m_w.geoms[geomID];
        switch (gi.kind) {
            case Kind::Sphere: return s.sphereMaterial[primID];
            case Kind::Cone: return s.coneMaterial[primID];
            case Kind::TessellatedCone: return s.coneMaterial[m_w.tessCone[primID]];
            case Kind::Mesh: return s.meshes[gi.index].material;
            case Kind::FlatTransformed: return s.objectSphereMaterial[primID];
            case Kind::Instance: break;
        }
        return 0;
    }

    void renderBand(uint8_t* color, uint8_t* depth, int row0) {
        const int W = m_opt.width, rows = std::min(kBandRows, m_opt.height - row0);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        alignas(64) int valid[16];
        alignas(64) RTCRayHit16 rh;
        Ray rays[16];
        for (int r = 0; r < rows; r += 4) {
            const int rr = std::min(4, rows - r);
            for (int i0 = 0; i0 < W; i0 += 4) {
                for (int k = 0; k < 16; ++k) {
                    const int i = i0 + (k & 3), dr = k >> 2;
                    valid[k] = (i < W && dr < rr) ? -1 : 0;
                    const Ray q = ray(std::min(i, W - 1), row0 + r + std::min(dr, rr - 1));
                    rays[k] = q;
                    rh.ray.org_x[k] = float(q.o.x - m_shift * q.d.x);
                    rh.ray.org_y[k] = float(q.o.y - m_shift * q.d.y);
                    rh.ray.org_z[k] = float(q.o.z - m_shift * q.d.z);
                    rh.ray.dir_x[k] = float(q.d.x);
                    rh.ray.dir_y[k] = float(q.d.y);
                    rh.ray.dir_z[k] = float(q.d.z);
                    rh.ray.tnear[k] = 0.0f;
                    rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
                    rh.ray.time[k] = 0.0f;
                    rh.ray.mask[k] = 0xffffffffu;
                    rh.ray.id[k] = unsigned(k);
                    rh.ray.flags[k] = 0;
                    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
                }
                rtcIntersect16(valid, m_rtc, &context, &rh);
                for (int k = 0; k < 16; ++k) {
                    if (!valid[k]) continue;
                    const size_t at = (size_t(r + (k >> 2)) * size_t(W) + size_t(i0 + (k & 3))) * 3;
                    uint8_t* c = color + at;
                    uint8_t* d = depth + at;
                    const unsigned g = rh.hit.geomID[k], p = rh.hit.primID[k], inst = rh.hit.instID[0][k];
                    if (g == RTC_INVALID_GEOMETRY_ID) {
                        const BgrBytes& b = m_w.scene.background;
                        c[0] = b.b, c[1] = b.g, c[2] = b.r;
                        d[0] = d[1] = d[2] = 0;
                        continue;
                    }
                    const BgrBytes& m = m_w.scene.materials[materialOf(g, p, inst)];
                    c[0] = m.b, c[1] = m.g, c[2] = m.r;
                    if (m_depth) {
                        const double t = depthOf(rays[k], g, p, inst, double(rh.ray.tfar[k]) - m_shift);
                        const double v = (m_opt.dmax - t) * m_depthScale;
                        d[0] = d[1] = d[2] = !(v > 0) ? 0 : v >= 255 ? 255 : static_cast<uint8_t>(v);
                    }
                }
            }
        }
        const size_t pixels = size_t(rows) * size_t(W), first = size_t(row0) * size_t(W);
        if (m_color) m_color->writePixels(color, pixels, first);
        if (m_depth) m_depth->writePixels(depth, pixels, first);
    }

    const World& m_w;
    const WorldOptions& m_opt;
    RTCScene m_rtc;
    double m_shift;
    double m_depthScale = 1;
    std::vector<double> m_x, m_y;
    std::unique_ptr<TgaStream> m_color, m_depth;
};

void embreeError(void*, RTCError code, const char* str) {
    std::fprintf(stderr, "embree_baseline: embree error %d: %s\n", static_cast<int>(code), str ? str : "");
    std::exit(1);
}

}  // namespace

void renderWorld(const WorldOptions& opt) {
    auto t0 = std::chrono::steady_clock::now();
    auto w = std::make_unique<World>();
    w->scene = readWorldScene(opt.input, opt.threads);
    const double parseMs = msSince(t0), parseCpu = cpuMs();

    t0 = std::chrono::steady_clock::now();
    RTCDevice dev = rtcNewDevice(("threads=" + std::to_string(opt.threads)).c_str());
    if (!dev) fail("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(dev, embreeError, nullptr);
    RTCScene rtc = build(dev, *w, opt);
    // Orthographic: origins moved back until the whole scene is in front of them.
    double shift = 0;
    if (w->scene.camera.kind == CameraKind::Orthographic) {
        RTCBounds b;
        rtcGetSceneBounds(rtc, &b);
        const Vec3& d = w->scene.camera.direction;
        double behind = -kInf;
        for (int k = 0; k < 8; ++k) {
            const double x = k & 1 ? b.upper_x : b.lower_x, y = k & 2 ? b.upper_y : b.lower_y,
                         z = k & 4 ? b.upper_z : b.lower_z;
            behind = std::max(behind, -(x * d.x + y * d.y + z * d.z));
        }
        if (std::isfinite(behind)) shift = std::max(0.0, behind) * 1.001 + 1e-3;
    }
    const double buildMs = msSince(t0), buildCpu = cpuMs();

    t0 = std::chrono::steady_clock::now();
    Renderer renderer(*w, opt, rtc, shift);
    renderer.run();
    const double renderMs = msSince(t0), renderCpu = cpuMs();
    t0 = std::chrono::steady_clock::now();
    renderer.close();
    const double writeMs = msSince(t0), writeCpu = cpuMs();
    if (opt.stats) {
        const WorldScene& s = w->scene;
        size_t triangles = 0;
        for (const Mesh& m : s.meshes) triangles += m.indices.size() / 3;
        std::fprintf(stderr,
                     "stats: parse_ms=%.1f build_ms=%.1f render_ms=%.1f write_ms=%.1f rays=%lld spheres=%zu "
                     "cones=%zu triangles=%zu transformed=%zu groups=%zu shift=%g\n",
                     parseMs, buildMs, renderMs, writeMs, static_cast<long long>(opt.width) * opt.height,
                     s.spheres.size(), s.cones.size(), triangles, s.objectSpheres.size(), s.groups.size(), shift);
        std::fprintf(stderr, "cpu: parse_ms=%.1f build_ms=%.1f render_ms=%.1f write_ms=%.1f\n", parseCpu,
                     buildCpu - parseCpu, renderCpu - buildCpu, writeCpu - renderCpu);
    }
    std::fflush(nullptr);
    std::_Exit(0);
}

}  // namespace embree_world
