#include "raytracer/sphere.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/back_faces.h"
#include "raytracer/depth_order.h"
#include "raytracer/flattening.h"
#include "raytracer/plain_sphere_block.h"
#include "raytracer/scene_grammar.h"

namespace rt {

namespace {

std::optional<double> firstAtOrAfter(const SphereRoots& roots, float tmin) {
    if (roots.t0 >= tmin) return roots.t0;
    if (roots.t1 >= tmin) return roots.t1;
    return std::nullopt;
}

// Ray Tracing Gems ch. 7 (Haines, Guenther, Akenine-Moeller, "Precision Improvements for
// Ray/Sphere Intersection", 2019): with f = o - p, b' = f.d, a = d.d, the discriminant is
// a (r^2 - |f - (b'/a) d|^2): the perpendicular vector is small where it matters, so nothing
// cancels. The roots are q/a and c/q with q = -(b' + copysign(sqrt(disc), b')), which never
// cancels either; q = 0 only for the double root t = 0 (b' = 0 = disc).
std::optional<SphereRoots> robustRoots(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p,
                                 double radius) {
    const glm::dvec3 f = o - p;
    const double a = glm::dot(d, d);
    const double b = glm::dot(f, d);
    const glm::dvec3 perp = f - (b / a) * d;
    const double disc = a * (radius * radius - glm::dot(perp, perp));
    if (disc < 0) return std::nullopt;
    const double q = -(b + std::copysign(squareRoot(disc), b));
    if (q == 0) return SphereRoots{0.0, 0.0};
    const double c = glm::dot(f, f) - radius * radius;
    const double r0 = q / a;
    const double r1 = c / q;
    return r0 < r1 ? SphereRoots{r0, r1} : SphereRoots{r1, r0};
}

}  // namespace

// With f = o - c, b = f.d, p = f - b d and g = r^2 - p.p evaluated in double, the bound
// follows each quantity's error through the standard model (robust.h), in Euclidean norms,
// each bounded above by the L1 norm (|x|_2 <= |x|_1) and the component bounds e by 2e
// (>= sqrt(3) e):
//   E_f = 2 e_o + u (|c| + |f|)                        rounded centre, origin, subtraction
//   E_b = E_f (1 + 2e_d) + (|f| + E_f) 2e_d + gamma(3) |f| (1 + 2e_d)
//   E_p = E_f + E_b (1 + 2e_d) + (|b| + E_b) 2e_d + u |b| (1 + 2e_d) + u |p|
//   E_g = 3.01 u r^2 + E_p (2|p| + E_p) + gamma(3) |p|^2 + u |g|
// The result is doubled: that covers the roundings made in evaluating these expressions
// (under 16 u relative) many times over. tests/unit/sphere_test.cpp checks the bound against
// exact evaluation across magnitudes.
SphereDiscriminant boundedDiscriminant(const glm::dvec3& o, double originError,
                                       const glm::dvec3& d, double directionError,
                                       const glm::dvec3& c, double radius) {
    constexpr double u = kUnitRoundoff;
    const glm::dvec3 f = o - c;
    const double b = f.x * d.x + f.y * d.y + f.z * d.z;
    const glm::dvec3 p = f - b * d;
    const double pp = p.x * p.x + p.y * p.y + p.z * p.z;
    const double rr = radius * radius;
    const double g = rr - pp;

    const double nf = std::fabs(f.x) + std::fabs(f.y) + std::fabs(f.z);
    const double nc = std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z);
    const double np = std::fabs(p.x) + std::fabs(p.y) + std::fabs(p.z);
    const double nb = std::fabs(b);
    const double eO = 2 * originError;
    const double eD = 2 * directionError;
    const double ef = eO + u * (nc + nf);
    const double eb = ef * (1 + eD) + (nf + ef) * eD + gamma(3) * nf * (1 + eD);
    const double ep = ef + eb * (1 + eD) + (nb + eb) * eD + u * nb * (1 + eD) + u * np;
    const double eg = 2 * (3.01 * u * rr + ep * (2 * np + ep) + gamma(3) * np * np + u * std::fabs(g)) +
                      kUnderflowSlack;
    return {Bounded{g, eg}, Bounded{b, 2 * eb + kUnderflowSlack}};
}

// For a direction d of any length (a Transform's object space, where d = M^-1 d_world keeps t
// a world t): with a = d.d, B = f.d / a, p = f - B d and g = r^2 - p.p, the roots are
// t = -B -+ sqrt(g / a), so (g / a, B) play the unit direction's (g, b). The bound follows
// boundedDiscriminant's (same norms and model), with nd = |d|_1 and E_d = 2 e_d:
//   E_a = E_d (2 nd + E_d) + gamma(3) nd^2           (required <= a/2)
//   E_inv = (2 E_a / a + u) / a                        1/a, rounded
//   E_b = E_f (nd + E_d) + |f| E_d + gamma(3) |f| nd   b = f.d
//   E_B = E_b inv + |b| E_inv + E_b E_inv + u |B|
//   E_p = E_f + E_B (nd + E_d) + |B| E_d + u |B| nd + u |p|
//   E_g as boundedDiscriminant's, and E_G = E_g inv + |g| E_inv + E_g E_inv + u |G|,
// doubled at the end as there. One division, no root.
SphereDiscriminant boundedDiscriminantAnyLength(const glm::dvec3& o, double originError,
                                                const glm::dvec3& d, double directionError,
                                                const glm::dvec3& c, double radius) {
    constexpr double u = kUnitRoundoff;
    const glm::dvec3 f = o - c;
    const double a = d.x * d.x + d.y * d.y + d.z * d.z;
    const double nd = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
    const double eD = 2 * directionError;
    const double ea = eD * (2 * nd + eD) + gamma(3) * nd * nd;
    if (!(ea <= a / 2) || !(a > 0)) {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();
        return {Bounded{0.0, kInfinity}, Bounded{0.0, kInfinity}};
    }
    const double inv = 1 / a;
    const double eInv = (2 * ea * inv + u) * inv;
    const double b = f.x * d.x + f.y * d.y + f.z * d.z;
    const double B = b * inv;
    const glm::dvec3 p = f - B * d;
    const double pp = p.x * p.x + p.y * p.y + p.z * p.z;
    const double rr = radius * radius;
    const double g = rr - pp;
    const double G = g * inv;

    const double nf = std::fabs(f.x) + std::fabs(f.y) + std::fabs(f.z);
    const double nc = std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z);
    const double np = std::fabs(p.x) + std::fabs(p.y) + std::fabs(p.z);
    const double ef = 2 * originError + u * (nc + nf);
    const double eb = ef * (nd + eD) + nf * eD + gamma(3) * nf * nd;
    const double eB = eb * inv + std::fabs(b) * eInv + eb * eInv + u * std::fabs(B);
    const double ep = ef + eB * (nd + eD) + std::fabs(B) * eD + u * std::fabs(B) * nd + u * np;
    const double eg = 3.01 * u * rr + ep * (2 * np + ep) + gamma(3) * np * np + u * std::fabs(g);
    const double eG = eg * inv + std::fabs(g) * eInv + eg * eInv + u * std::fabs(G);
    return {Bounded{G, 2 * eG + kUnderflowSlack}, Bounded{B, 2 * eB + kUnderflowSlack}};
}

namespace {

[[gnu::noinline]] std::optional<exact::Depth> exactDepthAlong(const Sphere& sphere, const Ray& r, float tmin) {
    return sphere.exactDepth(r.context().exactSource->exactRay(r.sample()), tmin);
}

}  // namespace

// The layout the comment on m_exact promises: a million spheres are 56 MB.
static_assert(sizeof(void*) != 8 || sizeof(Sphere) == 56, "a sphere is its vtable, material, centre, radius and one word");

Sphere::~Sphere() {
    delete keptInFrame();
    if (exactKind() == kExactIsOwned) delete ownedGeometry();
}

SceneNumber Sphere::exactNumber(int i) const {
    const double value = valueOf(i);
    switch (exactKind()) {
        case kExactIsDouble: return SceneNumber(value);
        case kExactIsShortestDecimal: return SceneNumber(value, ExactValue::shortestDecimalOf(value));
        default: return ownedGeometry()->numbers[i];
    }
}

const Sphere::ExactInFrame* Sphere::keptInFrame() const {
    const uintptr_t word = m_exact.load(std::memory_order_acquire);
    if ((word & kKindBits) == kExactIsOwned)
        return reinterpret_cast<const ExactGeometry*>(word & ~kKindBits)->inFrame.load(std::memory_order_acquire);
    return reinterpret_cast<const ExactInFrame*>(word & ~kKindBits);
}

bool Sphere::keepInFrame(const ExactInFrame* frame) const {
    uintptr_t word = m_exact.load(std::memory_order_acquire);
    if ((word & kKindBits) == kExactIsOwned) {
        const ExactInFrame* empty = nullptr;
        return reinterpret_cast<const ExactGeometry*>(word & ~kKindBits)
            ->inFrame.compare_exchange_strong(empty, frame, std::memory_order_acq_rel);
    }
    const auto address = reinterpret_cast<uintptr_t>(frame);
    if ((word & ~kKindBits) != 0 || (address & kKindBits) != 0) return false;  // (new aligns to 16: never the second)
    return m_exact.compare_exchange_strong(word, word | address, std::memory_order_acq_rel);
}

std::unique_ptr<Sphere::ExactInFrame> Sphere::exactInFrame(const exact::ExactRay& ray) const {
    // With w = centre - frame centre (rational), pu = w.axisU, pv = w.axisV, pz = w.direction:
    // each a rational dot product times one root (PlaneFrame::Axis).
    const exact::Tower& K = ray.field;
    const exact::PlaneFrame& frame = *ray.plane;
    std::array<exact::Rational, 3> w;
    for (int i = 0; i < 3; ++i) w[i] = exact::toRational(exactNumber(i)) - frame.center[i];
    const exact::Rational r = exact::toRational(exactNumber(3));
    return std::make_unique<ExactInFrame>(
        ExactInFrame{frame.id, frame.axisU.dot(K, w), frame.axisV.dot(K, w), frame.direction.dot(K, w), r * r});
}

const Sphere::ExactInFrame& Sphere::inFrame(const exact::ExactRay& ray,
                                            std::unique_ptr<ExactInFrame>& holder) const {
    const ExactInFrame* known = keptInFrame();
    if (known && known->frameId == ray.plane->id) return *known;
    holder = exactInFrame(ray);
    if (keepInFrame(holder.get())) return *holder.release();  // the first frame stays; others are not kept
    return *holder;
}

Sphere::Sphere(const SceneVec3& center, const SceneNumber& radius, const Material* material)
    : Object3D(material),
      m_center(center.x.value, center.y.value, center.z.value),
      m_radius(radius.value) {
    if (!(m_radius > 0) || !isGeometryMagnitude(m_radius))
        throw std::invalid_argument("sphere radius must be positive, from 1e-100 to 1e100");
    for (int i = 0; i < 3; ++i)
        if (!isGeometryMagnitude(m_center[i]))
            throw std::invalid_argument("sphere center coordinates must be 0 or of magnitude 1e-100 to 1e100");
    const SceneNumber numbers[4] = {center.x, center.y, center.z, radius};
    if (std::all_of(std::begin(numbers), std::end(numbers), [](const SceneNumber& n) { return isShortestDecimal(n); })) {
        m_exact.store(kExactIsShortestDecimal, std::memory_order_relaxed);
    } else if (!std::all_of(std::begin(numbers), std::end(numbers),
                            [](const SceneNumber& n) { return n.exact == ExactValue::fromDouble(n.value); })) {
        const auto* owned = new ExactGeometry{{numbers[0], numbers[1], numbers[2], numbers[3]}};
        m_exact.store(reinterpret_cast<uintptr_t>(owned) | kExactIsOwned, std::memory_order_relaxed);
    }
}

int Sphere::compareExactRadius(const Sphere& o) const {
    // Rounding to nearest keeps order: different doubles order their exact values alike.
    if (m_radius != o.m_radius) return m_radius < o.m_radius ? -1 : 1;
    if (sameExact(o, 3)) return 0;
    return cmp(exact::toRational(exactNumber(3)), exact::toRational(o.exactNumber(3)));
}

BoundingBox Sphere::boundingBox() const {
    // Exactly center +- radius, widened past the rounding of the inputs and of the sums.
    BoundingBox box;
    for (int i = 0; i < 3; ++i) {
        const double pad = 4 * kUnitRoundoff * (std::fabs(m_center[i]) + m_radius) + kUnderflowSlack;
        box.min[i] = m_center[i] - m_radius - pad;
        box.max[i] = m_center[i] + m_radius + pad;
    }
    return box;
}

std::optional<Bounded> Sphere::nearestT(const Ray& r, float tmin) const {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    if (!ctx.arithmetic.exact) {
        const auto roots = ctx.arithmetic.sphereRoots ? ctx.arithmetic.sphereRoots(o, d, m_center, m_radius)
                                                      : robustRoots(o, d, m_center, m_radius);
        if (!roots) return std::nullopt;
        const auto t = firstAtOrAfter(*roots, tmin);
        if (!t) return std::nullopt;
        return exactly(*t);
    }

    // The exact method: the robust form in double with a rigorous error bound.
    const SphereDiscriminant disc =
        ctx.unitDirection ? boundedDiscriminant(o, ctx.originError, d, ctx.directionError, m_center, m_radius)
                          : boundedDiscriminantAnyLength(o, ctx.originError, d, ctx.directionError, m_center, m_radius);
    const Bounded& g = disc.g;
    const Bounded& b = disc.b;
    if (g.certainlyNegative()) return std::nullopt;

    // The exact ray is built only if a decision needs it, out of line: an optional ExactRay
    // here would cost every call zeroing its 280 bytes (measured: an eighth of a transformed
    // sphere's test). At most two decisions ask, and both only where doubles cannot tell.
    auto exactDepthHere = [&]() { return exactDepthAlong(*this, r, tmin); };
    if (!g.certainlyPositive()) {
        if (ctx.exactSource) {
            if (!exactDepthHere()) return std::nullopt;
        } else if (g.value < 0) {
            return std::nullopt;
        }
    }
    const Bounded root = sqrtOfNonNegative(g);
    const Bounded t0 = -b - root;
    if (tmin == -std::numeric_limits<float>::infinity()) return t0;  // the nearer root counts

    // A finite tmin: which root is the first at or after it.
    const Bounded tMinB = exactly(static_cast<double>(tmin));
    for (const Bounded& t : {t0, -b + root}) {
        const int s = certainSignOfDifference(t, tMinB);
        if (s > 0) return t;
        if (s == 0) {
            if (!ctx.exactSource) {
                if (t.value >= tmin) return t;
                continue;
            }
            // exactDepth applies tmin itself: its root choice is the exact answer.
            const auto depth = exactDepthHere();
            if (!depth) return std::nullopt;
            return depth->rootSign < 0 ? t0 : -b + root;
        }
    }
    return std::nullopt;
}

std::optional<exact::Depth> Sphere::exactDepth(const exact::ExactRay& ray, float tmin) const {
    const exact::Tower& K = ray.field;
    exact::Depth near;
    near.rootSign = -1;
    if (ray.plane) {
        // In the frame of parallel rays: the perpendicular from the centre to the ray is
        // (u - pu, v - pv), so g = r^2 - (u - pu)^2 - (v - pv)^2 and t = pz -+ sqrt(g).
        std::unique_ptr<ExactInFrame> holder;
        const ExactInFrame* known = &inFrame(ray, holder);
        if (exact::isRational(known->pu) && exact::isRational(known->pv)) {
            // The centre's plane coordinates are rational (always so for an axis-aligned
            // camera; for a sphere on the camera's axis, for any): plain rationals.
            const exact::Rational du = ray.u - known->pu[0];
            const exact::Rational dv = ray.v - known->pv[0];
            near.radicand = K.constant(exact::Rational(known->r2 - du * du - dv * dv));
        } else {
            const exact::Number du = K.sub(K.constant(ray.u), known->pu);
            const exact::Number dv = K.sub(K.constant(ray.v), known->pv);
            near.radicand = K.sub(K.sub(K.constant(known->r2), K.mul(du, du)), K.mul(dv, dv));
        }
        near.base = known->pz;
    } else {
        const exact::Vec3& origin = ray.origin();
        const exact::Vec3& direction = ray.direction();
        exact::Number f[3];
        for (int i = 0; i < 3; ++i)
            f[i] = K.sub(origin[i], K.constant(exact::toRational(exactNumber(i))));
        const exact::Number b = K.add(K.add(K.mul(f[0], direction[0]), K.mul(f[1], direction[1])),
                                      K.mul(f[2], direction[2]));
        const exact::Number ff = K.add(K.add(K.mul(f[0], f[0]), K.mul(f[1], f[1])), K.mul(f[2], f[2]));
        const exact::Rational r = exact::toRational(exactNumber(3));
        if (ray.unitDirection) {
            // The direction is exactly unit: g = r^2 - |f - b d|^2 = r^2 - (f.f - b^2).
            near.radicand = K.add(K.sub(K.constant(r * r), ff), K.mul(b, b));
            near.base = K.scale(b, exact::Rational(-1));
        } else {
            // Any length, a = d.d > 0: t = -b/a -+ sqrt((b^2 - a (f.f - r^2)) / a^2).
            const exact::Number a = K.add(K.add(K.mul(direction[0], direction[0]), K.mul(direction[1], direction[1])),
                                          K.mul(direction[2], direction[2]));
            const exact::Number inverse = K.inverse(a);
            near.radicand = K.mul(K.sub(K.mul(b, b), K.mul(a, K.sub(ff, K.constant(r * r)))), K.mul(inverse, inverse));
            near.base = K.scale(K.mul(b, inverse), exact::Rational(-1));
        }
    }
    if (K.sign(near.radicand) < 0) return std::nullopt;
    if (tmin == -std::numeric_limits<float>::infinity()) return near;
    if (exact::atOrAfter(ray, near, tmin)) return near;
    exact::Depth far{near.base, near.radicand, +1};
    if (exact::atOrAfter(ray, far, tmin)) return far;
    return std::nullopt;
}

bool Sphere::intersect(const Ray& r, Hit& h, float tmin) {
    const auto t = nearestT(r, tmin);
    if (!t || compareDepths(r, *t, *this, h, tmin) >= 0) return false;
    h.set(t->value, t->error, m_material, this, r.pointAtParameter(t->value));
    return true;
}

glm::dvec3 Sphere::normalAt(const Ray& ray, const Hit& hit, float) const {
    // (p - c) / r, normalised again: p is the rounded hit point.
    const glm::dvec3 n = ray.pointAtParameter(hit.getT()) - m_center;
    const double length = std::sqrt(glm::dot(n, n));
    return length > 0 ? n / length : glm::dvec3(0.0);
}

std::optional<exact::NormalVector> Sphere::exactNormal(const exact::ExactRay&, const exact::ExactHit& hit, float) const {
    exact::Vec3 n = hit.point();
    for (int i = 0; i < 3; ++i) n[i] = hit.field.sub(n[i], hit.field.constant(exact::toRational(exactNumber(i))));
    return exact::NormalVector{std::move(n)};
}

// normalAt's (p - c) / |p - c| with p = o + t d: each coordinate of p - c errs by at most
// E = eo + |t| ed + et (|d_i| + ed) plus the roundings of t d_i, the sum, the centre and the
// difference (4u of the magnitudes involved); the exact p - c has length r, and normalising
// maps an error of |dv| <= sqrt(3) E to at most 2 |dv| / r, plus its own roundings (gamma(6)).
double Sphere::normalError(const Ray& ray, const Hit& hit, float) const {
    const RayContext& ctx = ray.context();
    const double t = std::fabs(hit.getT());
    double et = hit.getTError();
    if (!std::isfinite(et) || !std::isfinite(t) || !(m_radius > 0)) return std::numeric_limits<double>::infinity();
    const glm::dvec3& o = ray.getOrigin();
    const glm::dvec3& d = ray.getDirection();
    auto boundFor = [&](double tError) {
        double e = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double magnitude = std::fabs(o[i]) + t * std::fabs(d[i]) + std::fabs(m_center[i]);
            e = std::max(e, ctx.originError + t * ctx.directionError + tError * (std::fabs(d[i]) + ctx.directionError) +
                                4 * kUnitRoundoff * magnitude);
        }
        e = roundBoundUp(e);
        return roundBoundUp(2 * 1.7320508075688774 * e / (m_radius * (1 - 4 * kUnitRoundoff)) + gamma(6));
    };
    const double bound = boundFor(et);
    // Tight enough that a byte rarely lies within it (about 1e-9): no need to tighten.
    if (bound < 0x1p-30) return bound;
    {
        // The hit's own bound can be far looser than the ray's (an object-space ray inside
        // nested transforms: 1e-9): one interval Newton step on f(t) = |o + t d - c|^2 - r^2
        // at the computed t tightens it. With the exact t* within et of t (the mean value
        // theorem), t* - t = -f(t) / f'(x) for some x in [t - et, t + et], where
        // f'(x) = 2 d.(p + (x - t) d) lies within 2 |d|^2 et of 2 d.p.
        Bounded p[3], db[3];
        double dd = 0.0;
        for (int i = 0; i < 3; ++i) {
            db[i] = Bounded{d[i], ctx.directionError};
            p[i] = (Bounded{o[i], ctx.originError} - Bounded{m_center[i], kUnitRoundoff * std::fabs(m_center[i])}) +
                   exactly(hit.getT()) * db[i];
            dd += (std::fabs(d[i]) + ctx.directionError) * (std::fabs(d[i]) + ctx.directionError);
        }
        const Bounded r{m_radius, kUnitRoundoff * m_radius};
        const Bounded f = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - r * r;
        const Bounded dp = db[0] * p[0] + db[1] * p[1] + db[2] * p[2];
        const double slope = 2 * std::fabs(dp.value), slopeError = roundBoundUp(2 * dp.error + 2 * dd * (1 + 4 * kUnitRoundoff) * et);
        if (slope - slopeError > 0)
            et = std::min(et, roundBoundUp((std::fabs(f.value) + f.error) / (slope - slopeError) * (1 + 4 * kUnitRoundoff)));
    }
    return std::min(bound, boundFor(et));
}

int compareDepths(const Ray& ray, Bounded tA, const Object3D& a, const Hit& h, float tmin) {
    return compareDepths(ray, nullptr, tA, a, h, tmin);
}

int compareDepths(const Ray& ray, const DepthOrigin* originA, Bounded offsetA, const Object3D& a,
                  const Hit& h, float tmin) {
    if (!h.hasHit()) return -1;
    // From one origin, the offsets; else the whole depths.
    const bool sameOrigin = originA == h.getDepthOrigin();
    const Bounded tA = !sameOrigin && originA ? originA->total(offsetA) : offsetA;
    const Bounded tB = sameOrigin ? h.getDepthOffset() : Bounded{h.getT(), h.getTError()};
    const int s = certainSignOfDifference(tA, tB);
    if (s != 0) return s;
    // An object met again (the plane grid's tree finds what a cell's list held) is at the same
    // t: no exact arithmetic to know (a Transform's would take two exact depths).
    if (&a == h.getObject()) return 0;
    const RayContext& ctx = ray.context();
    // Duplicates (spheres) tie at every pixel they cover: no need for exact arithmetic to know.
    if (a.hasSameExactSurface(*h.getObject())) return 0;
    // The same object found again at the same t (an accelerator may reach a primitive by two
    // routes): its exact depth would be compared with itself, which is equal.
    if (&a == h.getObject() && tA.value == tB.value) return 0;
    if (ctx.exactSource && (tA.error > 0 || tB.error > 0)) {
        const exact::ExactRay exactRay = ctx.exactSource->exactRay(ray.sample());
        const auto da = a.exactDepth(exactRay, tmin);
        const auto db = h.getObject()->exactDepth(exactRay, tmin);
        if (da && db) return exact::compare(exactRay, *da, *db);
    }
    return tA.value < tB.value ? -1 : tA.value > tB.value ? 1 : 0;
}

bool Sphere::showsNoBackFaces(const Viewpoint& viewpoint) const {
    return sphereShowsNoBackFaces(viewpoint, m_center, m_radius);
}

// A sphere flattens as a sphere: the accelerators call its kernel (nearestT) directly.
void Flattening::addSphere(Sphere& sphere) { add(sphere, true); }

void Sphere::appendPrimitives(Flattening& into) { into.addSphere(*this); }

// The scene grammar's rule (scene_grammar.h): a sphere, with a positive radius.
namespace {

Object3D& parseSphere(SceneParser& in, int) {
    // A block written plainly (plain_sphere_block.h) is read in one pass over its bytes.
    if (const Material* material = in.materialSoFar()) {
        if (const auto plain = readPlainSphereBlock(in.tokens().text(), in.tokens().offsetOf(in.tokens().peek()))) {
            in.tokens().resumeAt(plain->end);
            return in.scene().spheres.emplace_back(plain->centerValue(), plain->radius.value, material,
                                                   Sphere::ShortestDecimals{});
        }
    }
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const Token centerKw = in.expectKeyword("center");
    const SceneVec3 center = in.parseVec3(centerKw);
    const Token radiusKw = in.expectKeyword("radius");
    const Token radiusToken = in.tokens().peek();
    const SceneNumber radius = in.parseNumber(radiusKw);
    if (!(radius.value > 0)) in.fail(radiusToken, "sphere radius must be positive, found " + describe(radiusToken));
    in.expectClose(keyword);
    return in.scene().spheres.emplace_back(center, radius, material);
}

}  // namespace

namespace rules {
extern const ObjectRule sphere{"Sphere", "sphere := Sphere { center V radius N }", parseSphere};
}  // namespace rules

}  // namespace rt
