#pragma once

#include <cstddef>
#include <functional>

#include <glm/vec3.hpp>

namespace rt {

class Object3D;
struct Scene;
struct Viewpoint;

// Whether any hit of a render of the scene may be back-facing, as the camera's rays are
// intersected now (Camera::setArithmetic): where none can be, and there are no lights, a
// colour is the material's own and no normal is worked out (renderer.cpp).
//
// Scene::backFacesPossible covers the objects: everything but a sphere may show a back face
// to some ray. A sphere shows only its near, outward-facing side to a ray of an orthographic
// camera (tmin is minus infinity: the nearer root counts). A perspective camera (tmin 0) sees
// a sphere's far side only from inside it or on it: if its centre is strictly outside, the
// roots t0 < t1 of |O + t D - C|^2 = R^2 have one sign (their product |O - C|^2 - R^2 > 0 for
// a unit D), so a hit at t >= 0 is the nearer root t0 = -b - sqrt(g) (b = D.(O - C)), where
// D.(P - C) = b + t0 = -sqrt(g) <= 0: never back-facing (the test is D.N > 0, strictly).
// That holds for the exact ray and the exact hit, which the exact method decides; it is
// claimed for the exact method only, and only where every sphere is certainly outside and
// small enough in magnitude that Sphere::normalError is finite at every hit (else shading
// falls back to the doubles' own back-face test, which this must not pre-empt). Below a
// Transform the same holds in object space, where the exact ray is the world's through the
// exact M^-1 and facing is the world's (d' = M^-1 d, n = (M^-1)^T n': d.n = d'.n'), for
// frames well conditioned enough that the bounds there stay finite too
// (TransformFrame::wellConditioned); an orthographic camera's scene with a Transform is
// shaded from the normal as before.
//
// The objects answer for themselves (Object3D::showsNoBackFaces, asked of the root): a sphere
// with sphereShowsNoBackFaces, a group with allShowNoBackFaces over its children, a transform
// by asking its child in its object space. The camera gives the viewpoint: its tmin, and the
// point its rays start from (Camera::singleViewpoint) if it has one.
bool backFacesPossible(const Scene& scene);

// A sphere's answer (its centre and radius the doubles nearest its decimals, within u of
// them): for a viewpoint whose nearer root counts, true; else whether the exact viewpoint lies
// strictly outside the exact sphere, in the viewpoint's space, with the magnitudes that keep
// Sphere::normalError finite; false where it cannot tell.
bool sphereShowsNoBackFaces(const Viewpoint& viewpoint, const glm::dvec3& center, double radius);
// A group's answer: whether every one of its count slots (objectAt(i), null slots aside) shows
// no back faces; a group reads its slots through objectAt since a built one may hold them in
// its flat list rather than its own. A long list (a million spheres) is split over the
// processors, each part stopping once any has found one that may.
bool allShowNoBackFaces(size_t count, const std::function<const Object3D*(size_t)>& objectAt,
                        const Viewpoint& viewpoint);

}  // namespace rt
