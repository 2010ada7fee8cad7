#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "raytracer/exact.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"

namespace rt {

class SceneParser;

// The grammar rule both solids share, "Keyword { base V <endKeyword> V radius N }" with a
// positive radius (noun names the solid in errors); make builds it, and what it throws for
// degenerate input is reported at endKeyword (capped_quadric.cpp).
using CappedQuadricFactory = std::unique_ptr<Object3D> (*)(const SceneVec3& base, const SceneVec3& end,
                                                           const SceneNumber& radius, const Material* material);
Object3D& parseCappedQuadric(SceneParser& in, const char* endKeyword, const char* noun, CappedQuadricFactory make);

// A capped quadric's numbers as written: base, end (a cylinder's top, a cone's apex), radius.
struct WrittenQuadric {
    SceneVec3 base, end;
    SceneNumber radius;
};

// The doubles a capped quadric computes with: base, end and radius as written, and the exact
// axis end - base, a.a and r^2 each rounded once to the nearest double; degenerate if base
// equals end exactly. geometryOf works them out with integers where the numbers are decimals
// of few digits (scene files), and with rationals otherwise: the same doubles either way.
struct QuadricGeometry {
    glm::dvec3 base{0.0}, end{0.0}, axis{0.0};
    double radius = 0, axis2 = 0, radius2 = 0;
    bool degenerate = false;
};
QuadricGeometry geometryOf(const WrittenQuadric& written);

// A number of the ray's field, for writing one formula for both the exact path and (with
// Bounded) the filtered one.
struct FieldScalar {
    const exact::Tower* field;
    exact::Number value;
};
inline FieldScalar operator+(const FieldScalar& a, const FieldScalar& b) { return {a.field, a.field->add(a.value, b.value)}; }
inline FieldScalar operator-(const FieldScalar& a, const FieldScalar& b) { return {a.field, a.field->sub(a.value, b.value)}; }
inline FieldScalar operator*(const FieldScalar& a, const FieldScalar& b) { return {a.field, a.field->mul(a.value, b.value)}; }

// The shared machinery of a solid bounded by a quadric side and flat caps perpendicular to its
// axis (a cylinder, a cone), with rational data: axis a = end - base, and along the ray
// o + t d, with w = o - base, the axial coordinate s(t) = (w + t d) . a, which runs from 0 at
// the base to a.a at the far end. The side is the zero set of A t^2 + 2 B t + C (coefficients
// from the dot products d.d, d.a, w.d, w.a, w.w, defined by the solid) with 0 <= s <= a.a;
// each cap is the disc at s = s_k of squared radius r_k^2: |w + t d|^2 a.a - s_k^2 <= r_k^2 a.a.
// All of them are closed sets: a ray through the rim hits.
//
// The nearest hit at t >= tmin is decided in Bounded arithmetic where its bounds can, and
// exactly in the ray's field where they cannot (the decisions are signs of polynomials in the
// scene's decimals and the ray's coordinates, and t is a root of a quadratic: an exact::Depth).
class CappedQuadric : public Object3D {
public:
    // For solids read plainly (quadric_run.h): every number the shortest decimal of its double.
    struct ShortestDecimals {};
    // A solid read plainly is made before its material is known (quadric_run.h).
    void setMaterial(const Material* material) { m_material = material; }
    ~CappedQuadric() override;

    // (CappedQuadricOf's: intersectAs, with the solid's filter inlined.)
    bool intersect(const Ray& r, Hit& h, float tmin) override = 0;
    BoundingBox boundingBox() const override;
    // The sphere missesBoundingSphere tests (capped_quadric.cpp).
    std::optional<BoundingSphere> boundingSphere() const override { return BoundingSphere{m_boundCentre, m_boundSphereRadius}; }
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;
    // The side's gradient (the axis at a cone's apex), -a on the base cap, a on the end cap; on
    // a rim the first of them, in that order, whose face the ray sees (n.d <= 0), else the
    // first (as normalAt picks it).
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                   float tmin) const override;
    // From the side's gradient in Bounded arithmetic at the hit point's bounds; 2 (nothing
    // known) where the filter cannot name the face alone (a rim, an exact fallback) or cannot
    // bound the gradient away from zero (near a cone's apex).
    double normalError(const Ray& ray, const Hit& hit, float tmin) const override;

protected:
    // From its geometry (capped_quadric.cpp: what the rounded doubles are) and the numbers as
    // written: null if each is the shortest decimal of its double (isShortestDecimal), as every
    // plainly written number is; then no exact value is kept until an exact decision needs one.
    // endCap: whether the end (s = a.a) is closed by a disc of the solid's radius too (the base
    // always is). Throws std::invalid_argument (naming what and endName) if base equals end or
    // the radius is not positive.
    CappedQuadric(const char* what, const char* endName, const QuadricGeometry& geometry,
                  std::unique_ptr<const WrittenQuadric> written, bool endCap, const Material* material);
    // From the numbers as written (the C++ API's and the grammar rule's way).
    CappedQuadric(const char* what, const char* endName, const SceneVec3& base, const SceneVec3& end,
                  const SceneNumber& radius, bool endCap, const Material* material);

    // The exact values the exact path decides with, worked out from the written numbers at the
    // first exact decision about this solid (a handful of a large scene's solids need one), then
    // kept: a million solids need not carry ten rationals each.
    struct ExactData {
        exact::Rational base[3], axis[3], axis2;
        exact::Rational radius2;  // the solid's radius squared (at its base)
        exact::Rational cap2[2];  // squared cap radii at s = 0 and s = a.a, < 0: no cap
    };
    const ExactData& exactData() const;

    struct Coefficients {
        Bounded a, b, c;
    };
    struct ExactCoefficients {
        FieldScalar a, b, c;
    };
    // The side's quadratic from the dot products (dd = d.d, da = d.a, wd = w.d, wa = w.a,
    // ww = w.w), in both number types.
    virtual Coefficients side(Bounded dd, Bounded da, Bounded wd, Bounded wa, Bounded ww) const = 0;
    virtual ExactCoefficients side(const FieldScalar& dd, const FieldScalar& da, const FieldScalar& wd,
                                   const FieldScalar& wa, const FieldScalar& ww) const = 0;
    // The side's outward normal (not normalised) at a point p of it, w = p - base: in doubles
    // (normalAt's), in Bounded arithmetic (the same formula, for normalError's bound) and
    // exactly (w an element vector of field).
    virtual glm::dvec3 sideNormal(const glm::dvec3& w) const = 0;
    virtual void sideNormal(const Bounded w[3], Bounded n[3]) const = 0;
    virtual exact::Vec3 sideNormal(const exact::Tower& field, const exact::Vec3& w) const = 0;

    // The data ordered by use: first, with the vtable and the material, what every ray the
    // accelerator offers needs (missesBoundingSphere); then, within the first 128 bytes, the
    // rest of what the filter reads; then what only the box, the exact path and the errors'
    // text read. (Not aligned to a cache line: an over-aligned allocation costs a million
    // solids about 120 MB more than their 184 bytes each.)
    glm::dvec3 m_boundCentre{0.0};  // a sphere holding the solid (capped_quadric.cpp)
    double m_boundSphereRadius = 0;
    glm::dvec3 m_base, m_axis;          // base as written, axis = end - base rounded once
    double m_axis2 = 0;                 // the exact a.a rounded once
    double m_radius2Double = 0;         // the exact r^2 rounded once
    double m_cap2Double[2] = {-1, -1};  // squared cap radii rounded once, < 0: no cap
    glm::dvec3 m_end;                   // as written
    double m_radius = 0;                // as written
    double m_boundRadius = 0;  // bounds the distance of any point of the solid from its axis

    // Which candidate (0, 1: the side's smaller and larger root; 2, 3: the caps) is the nearest
    // at t >= tmin; nullopt for a miss. The filtered path may also answer "unsure".
    enum class Verdict { Hit, Miss, Unsure };
    virtual Verdict filtered(const Ray& r, float tmin, int& candidate, Bounded& t) const = 0;
    // filtered() for the solid whose side's quadratic Solid::coefficients gives (CappedQuadricOf's),
    // inlined: defined and instantiated for Cylinder and Cone in capped_quadric.cpp.
    template <typename Solid>
    Verdict filteredAs(const Ray& r, float tmin, int& candidate, Bounded& t) const;
    // intersect() with filteredAs<Solid>: one virtual call per ray and solid, not two.
    template <typename Solid>
    bool intersectAs(const Ray& r, Hit& h, float tmin);

private:
    bool missesBoundingSphere(const glm::dvec3& o, const glm::dvec3& d, double originError, double directionError) const;
    // The side's polynomial certainly has no zero between the cap planes (capped_quadric.cpp).
    static bool sideOfOneSignWithin(const Coefficients& q, const Bounded& wa, const Bounded& da, const Bounded& aa);
    // tied, if given, receives every candidate at exactly the nearest t.
    std::optional<std::pair<int, exact::Depth>> exactNearest(const exact::ExactRay& ray, float tmin,
                                                             std::vector<int>* tied = nullptr) const;
    // The numbers as written, each the shortest decimal of its double when null.
    WrittenQuadric written() const;

    std::unique_ptr<const WrittenQuadric> m_written;
    mutable std::atomic<const ExactData*> m_exactData{nullptr};  // set once, then read by any thread; owned
};

// A solid whose side's quadratic Derived::coefficients(dd, da, wd, wa, ww, aa, r2, a, b, c)
// and outward normal Derived::gradient(w, a, aa, r2, n) give once, for any number type: this
// writes CappedQuadric's side() and sideNormal() overloads with them, and its intersect() and
// filtered() with that quadratic inlined into the filter.
template <typename Derived>
class CappedQuadricOf : public CappedQuadric {
protected:
    using CappedQuadric::CappedQuadric;

public:
    bool intersect(const Ray& r, Hit& h, float tmin) override { return intersectAs<Derived>(r, h, tmin); }

private:
    Verdict filtered(const Ray& r, float tmin, int& candidate, Bounded& t) const override {
        return filteredAs<Derived>(r, tmin, candidate, t);
    }
    Coefficients side(Bounded dd, Bounded da, Bounded wd, Bounded wa, Bounded ww) const override {
        Coefficients q;
        const Bounded aa{m_axis2, kUnitRoundoff * m_axis2};
        const Bounded r2{m_radius2Double, 2 * kUnitRoundoff * m_radius2Double};
        Derived::coefficients(dd, da, wd, wa, ww, aa, r2, q.a, q.b, q.c);
        return q;
    }
    ExactCoefficients side(const FieldScalar& dd, const FieldScalar& da, const FieldScalar& wd,
                           const FieldScalar& wa, const FieldScalar& ww) const override {
        const exact::Tower& K = *dd.field;
        ExactCoefficients q{dd, dd, dd};
        const ExactData& e = exactData();
        Derived::coefficients(dd, da, wd, wa, ww, FieldScalar{&K, K.constant(e.axis2)},
                              FieldScalar{&K, K.constant(e.radius2)}, q.a, q.b, q.c);
        return q;
    }
    glm::dvec3 sideNormal(const glm::dvec3& w) const override {
        const double wv[3] = {w.x, w.y, w.z}, a[3] = {m_axis.x, m_axis.y, m_axis.z};
        double n[3];
        Derived::gradient(wv, a, m_axis2, m_radius2Double, n);
        return {n[0], n[1], n[2]};
    }
    void sideNormal(const Bounded w[3], Bounded n[3]) const override {
        Bounded a[3];
        for (int i = 0; i < 3; ++i) a[i] = Bounded{m_axis[i], kUnitRoundoff * std::fabs(m_axis[i])};
        const Bounded aa{m_axis2, kUnitRoundoff * m_axis2};
        const Bounded r2{m_radius2Double, 2 * kUnitRoundoff * m_radius2Double};
        Derived::gradient(w, a, aa, r2, n);
    }
    exact::Vec3 sideNormal(const exact::Tower& K, const exact::Vec3& w) const override {
        const ExactData& e = exactData();
        FieldScalar ws[3], a[3], n[3];
        for (int i = 0; i < 3; ++i) {
            ws[i] = FieldScalar{&K, w[static_cast<size_t>(i)]};
            a[i] = FieldScalar{&K, K.constant(e.axis[i])};
        }
        Derived::gradient(ws, a, FieldScalar{&K, K.constant(e.axis2)}, FieldScalar{&K, K.constant(e.radius2)}, n);
        return {std::move(n[0].value), std::move(n[1].value), std::move(n[2].value)};
    }
};

}  // namespace rt
