#include "raytracer/shading.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "raytracer/object3d.h"

namespace rt {

namespace {

uint8_t byteOf(double c) {
    const double v = 255.0 * c;
    if (!(v >= 0)) return 0;  // NaN too
    if (v >= 255) return 255;
    return static_cast<uint8_t>(v);
}

// floor(v) clamped to 0..255.
int clampedFloor(double v) {
    if (!(v >= 0)) return 0;
    if (v >= 255) return 255;
    return static_cast<int>(v);
}

// The nearest double of a decimal of the scene: within u of itself.
Bounded nearest(double v) { return Bounded{v, kUnitRoundoff * std::fabs(v)}; }

Bounded dot(const Bounded* a, const Bounded* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// x^e for the exact x within x's bound (x certainly positive) and the exact exponent e, or
// (exponentExact false) within u of e; libm's pow errs by less than 2 ulp (4u of the result
// covers it). With x = v (1 + s), |s| <= r = error / v < 1, and y = max(e, 1) r < 1/2:
// 1 - (1 - r)^e <= y (Bernoulli for e >= 1, concavity for e < 1) and (1 + r)^e - 1 <=
// exp(y) - 1 <= y / (1 - y), so the relative error is at most y / (1 - y): one pow. Else x^e
// is monotone in x and in e, and its extremes lie at the corners: five.
Bounded boundedPower(Bounded x, double e, bool exponentExact) {
    const double p = std::pow(x.value, e);
    const double y = std::max(e, 1.0) * (x.error / x.value) * (1 + 4 * kUnitRoundoff);
    if (exponentExact && y < 0.5)
        return Bounded{p, roundBoundUp(p * (y / (1 - y) * (1 + 4 * kUnitRoundoff) + 4 * kUnitRoundoff))};
    const double lo = std::max(x.value - x.error, 0.0), hi = x.value + x.error;
    const double eLo = e * (1 - 2 * kUnitRoundoff), eHi = e * (1 + 2 * kUnitRoundoff);
    const double pLo = std::min(std::pow(lo, eLo), std::pow(lo, eHi)) * (1 - 4 * kUnitRoundoff);
    const double pHi = std::max(std::pow(hi, eLo), std::pow(hi, eHi)) * (1 + 4 * kUnitRoundoff);
    return Bounded{p, roundBoundUp(std::max(pHi - p, p - pLo))};
}

// The exact normal n / |n| rounded to doubles, within error per coordinate: a second filter
// for the bytes normalAt's doubles could not decide. It is far tighter than normalAt's bound
// where that one is loose (a hit's t inside nested transforms, whose error the normal
// inherits), and far cheaper than the exact colour's tower of square roots.
bool roundedExactNormal(LazyExactHit& exactHit, glm::dvec3& unit, double& error) {
    const exact::Vec3* n = exactHit.normal();
    if (!n) return false;
    const exact::Tower& K = exactHit.hit()->field;
    glm::dvec3 v;
    double e = 0.0;
    for (int i = 0; i < 3; ++i) {
        double ei = 0.0;
        v[i] = exact::approximateWithin(K, (*n)[static_cast<size_t>(i)], ei);
        e = std::max(e, ei);
    }
    if (!std::isfinite(e) || !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
    // As for any normal: the exact n is at least |v| - sqrt(3) e long, and normalising maps the
    // error to 2 sqrt(3) e / that, plus its own roundings.
    constexpr double kSqrt3 = 1.7320508075688774;
    const double length = squareRoot(glm::dot(v, v));
    const double shortest = length * (1 - 4 * kUnitRoundoff) - kSqrt3 * e * (1 + 4 * kUnitRoundoff);
    if (!(shortest > 0)) return false;
    unit = v / length;
    error = roundBoundUp(2 * kSqrt3 * e / shortest * (1 + 4 * kUnitRoundoff)) + gamma(4);
    return true;
}

}  // namespace

bool LazyExactHit::exactRay() const {
    const RayContext& ctx = m_ray.context();
    return ctx.exactSource && ctx.arithmetic.exact && m_hit.getObject();
}

bool LazyExactHit::exactShading() const {
    if (!m_checked) {
        m_exact = exactRay() && std::isfinite(m_normalError = m_hit.getObject()->normalError(m_ray, m_hit, m_tmin));
        m_checked = true;
    }
    return m_exact;
}

void LazyExactHit::build() {
    m_built = true;
    if (!exactRay()) return;
    const Object3D& object = *m_hit.getObject();
    const exact::ExactRay ray = m_ray.context().exactSource->exactRay(m_ray.sample());
    const auto depth = object.exactDepth(ray, m_tmin);
    if (!depth) return;
    m_exactHit = exact::exactHitOf(ray, *depth);
    m_normal = object.exactNormal(ray, *m_exactHit, m_tmin);
}

const exact::ExactHit* LazyExactHit::hit() {
    if (!m_built) build();
    return m_exactHit ? &*m_exactHit : nullptr;
}

const exact::Vec3* LazyExactHit::normal() {
    if (!m_built) build();
    return m_normal ? &m_normal->coordinates : nullptr;
}

Shader::Shader(const std::vector<DirectionalLight>& lights, const Color& ambientLight, bool shadeBack,
               bool specularFix)
    : m_lights(lights),
      m_ambient(lights.empty() ? glm::dvec3(1.0) : ambientLight.precise),
      m_exact(lights, ambientLight, specularFix),
      m_shadeBack(shadeBack),
      m_specularFix(specularFix) {
    for (size_t i = 0; i < lights.size(); ++i) {
        // -dir / |dir| at 512 bits, rounded: its bound is the measured distance plus slack.
        exact::Rational minus[3];
        for (int k = 0; k < 3; ++k) minus[k] = -m_exact.lights[i].direction[static_cast<size_t>(k)];
        double error = 0.0;
        const auto unit = exact::unitVector(minus, &error);
        m_lightData.push_back(LightData{glm::dvec3(unit[0], unit[1], unit[2]), error * (1 + 4 * kUnitRoundoff) + 0x1p-200,
                                        lights[i].colorValue,
                                        (std::fabs(unit[0]) + std::fabs(unit[1]) + std::fabs(unit[2])) * (1 + 4 * kUnitRoundoff),
                                        glm::abs(lights[i].colorValue)});
        m_maxTowardError = std::max(m_maxTowardError, m_lightData.back().towardError);
        m_maxTowardNorm1 = std::max(m_maxTowardNorm1, m_lightData.back().towardNorm1);
    }
}

std::array<uint8_t, 3> Shader::bytesOf(const glm::dvec3& c) { return {byteOf(c.x), byteOf(c.y), byteOf(c.z)}; }

glm::dvec3 Shader::color(const Material& material, const glm::dvec3& normal, const glm::dvec3& rayDirection) const {
    glm::dvec3 n = normal;
    if (backFacing(rayDirection, n)) {
        if (!m_shadeBack) return glm::dvec3(0.0);
        n = -n;
    }
    if (m_lights.empty()) return material.diffuse().precise;
    const glm::dvec3 k = material.diffuse().precise;
    const glm::dvec3 ks = material.specular().precise;
    const bool specular = material.hasSpecular();
    const glm::dvec3 view = -rayDirection;
    glm::dvec3 c = m_ambient * k;
    for (const LightData& light : m_lightData) {
        const double d = glm::dot(n, light.towardLight);
        if (!(d > 0)) continue;  // no diffuse, and (as the course's images show) no highlight
        glm::dvec3 term = d * k;
        if (specular) {
            const glm::dvec3 half = light.towardLight + view;
            const double length = std::sqrt(glm::dot(half, half));
            const double nh = length > 0 ? glm::dot(n, half) / length : 0.0;
            double spec = nh > 0 ? std::pow(nh, material.exponent()) : 0.0;
            if (m_specularFix) spec *= d;
            term += spec * ks;
        }
        c += light.color * term;
    }
    return c;
}

// The formula of color in doubles, with error bounds worked out from the inputs' bounds (en
// for the normal's components, eL the largest of the lights', ev the view's):
//  - d = N.L within ed = eL |N|_1 + en max |L|_1 + 3 en eL + gamma(3) |N|_1 (1 + eL), the
//    same bound for every light;
//  - H = L + V within eH = eL + ev + 4u per component; N.H / |H| is the cosine of N and H,
//    within |N|_2 2 sqrt(3) eH / (|H| - sqrt(3) eH) + sqrt(3) en + gamma(8) 4; x^e within the
//    relative bound of boundedPower (es; with the lobe fix, of the product with d);
//  - c_j = A_j kd_j + sum over lit lights of lc_j (kd_j d + ks_j s) then errs by at most
//    S_j (|kd_j| ed + |ks_j| max es) from those bounds (S_j: the sum of the lit lights' |lc_j|),
//    plus gamma(4 lights + 8) of its terms' magnitudes, |A_j kd_j| + S_j (|kd_j| max d +
//    |ks_j| max s): the roundings of the scene's decimals and of every product and sum.
// nullopt where a sign cannot be told (or the power's bound is too loose): boundedColor then
// works it out operation by operation, or exact arithmetic decides.
std::optional<std::array<Bounded, 3>> Shader::quickBoundedColor(const Material& material, const glm::dvec3& n,
                                                                double en, const glm::dvec3& rayDirection,
                                                                double ev, std::array<bool, 3>* ambientOnly) const {
    const glm::dvec3& kd = material.diffuse().precise;
    const glm::dvec3& ks = material.specular().precise;
    const bool specular = material.hasSpecular();
    const double e = material.exponent();
    constexpr double kSqrt3 = 1.7320508075688774;
    const double eL = m_maxTowardError;
    const double n1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    const double ed = roundBoundUp(eL * n1 + en * m_maxTowardNorm1 + 3 * en * eL + gamma(3) * n1 * (1 + eL));
    glm::dvec3 c = m_ambient * kd;
    glm::dvec3 litColor(0.0);  // S_j
    double dMax = 0.0, sMax = 0.0, esMax = 0.0;
    for (const LightData& light : m_lightData) {
        const double d = glm::dot(n, light.towardLight);
        if (d < -ed) continue;
        if (!(d > ed)) return std::nullopt;
        double s = 0.0;
        if (specular) {
            const glm::dvec3 half = light.towardLight - rayDirection;
            const double eH = eL + ev + 4 * kUnitRoundoff;
            const double length = squareRoot(glm::dot(half, half));
            const double gap = length - kSqrt3 * eH;
            if (!(gap > 4 * kSqrt3 * eH)) return std::nullopt;
            const double nh = glm::dot(n, half) / length;
            const double enh = roundBoundUp((1 + 2 * en) * 2 * kSqrt3 * eH / gap * (1 + 4 * kUnitRoundoff) +
                                            kSqrt3 * en + gamma(8) * 4);
            if (nh > enh) {
                const double y = std::max(e, 1.0) * (enh / nh) * (1 + 4 * kUnitRoundoff);
                if (!material.exponentIsDouble() || !(y < 0.5)) return std::nullopt;
                s = std::pow(nh, e);
                double es = roundBoundUp(s * (y / (1 - y) * (1 + 4 * kUnitRoundoff) + 4 * kUnitRoundoff));
                if (m_specularFix) {
                    es = roundBoundUp(es * d + s * ed + es * ed);
                    s *= d;
                }
                esMax = std::max(esMax, es);
                sMax = std::max(sMax, s);
            } else if (!(nh < -enh)) {
                return std::nullopt;
            }
        }
        c += light.color * (kd * d + ks * s);
        litColor += light.absColor;
        dMax = std::max(dMax, d);
    }
    const double rounding = gamma(4 * static_cast<int>(m_lightData.size()) + 8);
    std::array<Bounded, 3> out;
    for (int j = 0; j < 3; ++j) {
        const double akd = std::fabs(kd[j]), aks = std::fabs(ks[j]);
        const double propagated = litColor[j] * (akd * ed + aks * esMax);
        const double magnitude = std::fabs(m_ambient[j] * kd[j]) + litColor[j] * (akd * dMax + aks * sMax);
        // No error propagated: no light adds to the channel (a light without it, a black kd).
        if (ambientOnly) (*ambientOnly)[static_cast<size_t>(j)] = propagated == 0;
        out[static_cast<size_t>(j)] =
            Bounded{c[j], roundBoundUp(propagated * (1 + 4 * kUnitRoundoff) * (1 + rounding) + rounding * magnitude)};
    }
    return out;
}

// The same formula as color, each operation with its error bound (after the quick bound).
std::optional<std::array<Bounded, 3>> Shader::boundedColor(const Material& material, const glm::dvec3& normal,
                                                           double normalError, const glm::dvec3& rayDirection,
                                                           double directionError,
                                                           std::array<bool, 3>* ambientOnly) const {
    if (!m_lights.empty() && std::isfinite(normalError))
        if (auto quick = quickBoundedColor(material, normal, normalError, rayDirection, directionError, ambientOnly))
            return quick;
    const glm::dvec3& kd = material.diffuse().precise;
    const glm::dvec3& ks = material.specular().precise;
    std::array<Bounded, 3> c;
    for (int j = 0; j < 3; ++j) c[static_cast<size_t>(j)] = nearest(m_ambient[j]) * nearest(kd[j]);
    if (ambientOnly) *ambientOnly = {true, true, true};
    if (m_lights.empty()) return c;
    if (!std::isfinite(normalError)) return std::nullopt;
    const bool specular = material.hasSpecular();
    Bounded n[3], view[3];
    for (int i = 0; i < 3; ++i) {
        n[i] = Bounded{normal[i], normalError};
        view[i] = Bounded{-rayDirection[i], directionError};
    }
    for (size_t l = 0; l < m_lightData.size(); ++l) {
        const LightData& light = m_lightData[l];
        Bounded toward[3];
        for (int i = 0; i < 3; ++i) toward[i] = Bounded{light.towardLight[i], light.towardError};
        const Bounded d = dot(n, toward);
        if (d.certainlyNegative()) continue;
        if (!d.certainlyPositive()) return std::nullopt;
        Bounded spec = exactly(0.0);
        if (specular) {
            Bounded half[3];
            for (int i = 0; i < 3; ++i) half[i] = toward[i] + view[i];
            const Bounded hh = dot(half, half);
            if (!hh.certainlyPositive()) return std::nullopt;
            const Bounded nh = dot(n, half) / sqrtOfNonNegative(hh);
            if (nh.certainlyPositive()) {
                spec = boundedPower(nh, material.exponent(), material.exponentIsDouble());
                if (m_specularFix) spec = spec * d;
            } else if (!nh.certainlyNegative()) {
                return std::nullopt;
            }
        }
        for (int j = 0; j < 3; ++j) {
            const bool adds = light.color[j] != 0 && (kd[j] != 0 || (spec.value != 0 && ks[j] != 0));
            if (!adds) continue;  // exactly nothing (a light without this channel, say)
            if (ambientOnly) (*ambientOnly)[static_cast<size_t>(j)] = false;
            const Bounded term = d * nearest(kd[j]) + spec * nearest(ks[j]);
            c[static_cast<size_t>(j)] = c[static_cast<size_t>(j)] + nearest(light.color[j]) * term;
        }
    }
    return c;
}

std::optional<std::array<Bounded, 3>> Shader::filteredSurface(const Ray& ray, const Hit& hit, const glm::dvec3& normal,
                                                              LazyExactHit& exactHit, bool& flipped,
                                                              bool& black, std::array<bool, 3>* ambientOnly) const {
    const Material& material = *hit.getMaterial();
    flipped = backFacing(ray, hit, normal, exactHit);
    black = flipped && !m_shadeBack;
    if (black) return std::array<Bounded, 3>{exactly(0.0), exactly(0.0), exactly(0.0)};
    if (m_lights.empty()) {
        const glm::dvec3& k = material.diffuse().precise;
        return std::array<Bounded, 3>{nearest(k.x), nearest(k.y), nearest(k.z)};
    }
    return boundedColor(material, flipped ? -normal : normal, exactHit.normalError(),
                        ray.getDirection(), ray.context().directionError, ambientOnly);
}

std::array<uint8_t, 3> Shader::ambientBytes(const Material& material) const {
    // Asked at every pixel of a face no light reaches when 255 ambient kd is an integer (0.2
    // of white: 51): the last answer of this thread is kept.
    thread_local const Shader* lastShader = nullptr;
    thread_local const Material* lastMaterial = nullptr;
    thread_local std::array<uint8_t, 3> lastBytes{};
    if (lastShader == this && lastMaterial == &material) return lastBytes;
    std::array<uint8_t, 3> bytes{};
    for (size_t j = 0; j < 3; ++j) {
        const exact::Rational scaled = m_exact.ambient[j] * material.diffuse().exact[j] * 255;
        mpz_class floor;
        mpz_fdiv_q(floor.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
        bytes[j] = floor < 0 ? 0 : floor > 255 ? 255 : static_cast<uint8_t>(floor.get_si());
    }
    lastShader = this;
    lastMaterial = &material;
    lastBytes = bytes;
    return bytes;
}

std::array<uint8_t, 3> Shader::colorBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal, float tmin) const {
    LazyExactHit exactHit(ray, hit, tmin);
    return colorBytes(ray, hit, normal, exactHit);
}

std::array<uint8_t, 3> Shader::colorBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal,
                                          LazyExactHit& exactHit) const {
    const Material& material = *hit.getMaterial();
    if (!exactHit.exactShading()) {
        if (!m_shadeBack && backFacing(ray.getDirection(), normal)) return {0, 0, 0};
        if (m_lights.empty()) return material.diffuse().bytes;
        return bytesOf(color(material, normal, ray.getDirection()));
    }
    bool flipped = false, black = false;
    std::array<bool, 3> ambientOnly{false, false, false};
    const auto bounded = filteredSurface(ray, hit, normal, exactHit, flipped, black, &ambientOnly);
    if (black) return {0, 0, 0};
    // Flat colours keep their exact bytes (0.1 gives 25, where a double product could not).
    if (m_lights.empty()) return material.diffuse().bytes;
    std::array<int, 3> lo{0, 0, 0}, hi{255, 255, 255};
    bool decided = bounded.has_value();
    if (bounded) {
        for (size_t j = 0; j < 3; ++j) {
            // 255 c, within 255 e and its own rounding (u of it).
            const double v = 255.0 * (*bounded)[j].value;
            const double e = roundBoundUp(255.0 * (*bounded)[j].error + kUnitRoundoff * std::fabs(v));
            lo[j] = clampedFloor(v - e);
            hi[j] = clampedFloor(v + e);
            if (lo[j] != hi[j] && ambientOnly[j]) lo[j] = hi[j] = ambientBytes(material)[j];
            decided = decided && lo[j] == hi[j];
        }
    }
    if (decided) return {static_cast<uint8_t>(lo[0]), static_cast<uint8_t>(lo[1]), static_cast<uint8_t>(lo[2])};
    const Object3D* object = hit.getObject();
    glm::dvec3 unit;
    double unitError = 0.0;
    if (!object->hasConstantNormal() && roundedExactNormal(exactHit, unit, unitError)) {
        std::array<bool, 3> ambient{false, false, false};
        if (const auto refined = boundedColor(material, flipped ? -unit : unit, unitError, ray.getDirection(),
                                              ray.context().directionError, &ambient)) {
            decided = true;
            for (size_t j = 0; j < 3; ++j) {
                const double v = 255.0 * (*refined)[j].value;
                const double e = roundBoundUp(255.0 * (*refined)[j].error + kUnitRoundoff * std::fabs(v));
                int l = clampedFloor(v - e), h = clampedFloor(v + e);
                if (l != h && ambient[j]) l = h = ambientBytes(material)[j];
                lo[j] = std::max(lo[j], l);
                hi[j] = std::min(hi[j], h);
                decided = decided && lo[j] == hi[j];
            }
            if (decided) return {static_cast<uint8_t>(lo[0]), static_cast<uint8_t>(lo[1]), static_cast<uint8_t>(lo[2])};
        }
    }

    // Exactly. A constant normal and no highlight: the colour is the object's, decided once.
    const bool constant = object->hasConstantNormal() && !material.hasSpecular();
    if (constant) {
        const std::lock_guard lock(m_cacheMutex);
        const auto found = m_colorCache.find({object, flipped});
        if (found != m_colorCache.end()) return found->second;
    }
    const auto exactColor = exactColorOf(material, exactHit, flipped);
    if (!exactColor) return bytesOf(color(material, normal, ray.getDirection()));
    std::array<uint8_t, 3> out{};
    for (size_t j = 0; j < 3; ++j)
        out[j] = lo[j] == hi[j] ? static_cast<uint8_t>(lo[j])
                                : exactColorByte(*exactColor, static_cast<int>(j), lo[j], hi[j]);
    if (constant) {
        const std::lock_guard lock(m_cacheMutex);
        m_colorCache.emplace(std::make_pair(object, flipped), out);
    }
    return out;
}

std::optional<ExactColor> Shader::exactColorOf(const Material& material, LazyExactHit& exactHit, bool flipped) const {
    const exact::ExactHit* hit = exactHit.hit();
    const exact::Vec3* normal = exactHit.normal();
    if (!hit || !normal) return std::nullopt;
    exact::Vec3 n = *normal;
    if (flipped)
        for (auto& c : n) c = hit->field.scale(c, exact::Rational(-1));
    return exactColor(m_exact, material, *hit, n);
}

bool Shader::backFacing(const glm::dvec3& rayDirection, const glm::dvec3& normal) {
    return glm::dot(rayDirection, normal) > 0x1p-40;
}

bool Shader::backFacing(const Ray& ray, const Hit&, const glm::dvec3& normal, LazyExactHit& exactHit) const {
    if (!exactHit.exactShading()) return backFacing(ray.getDirection(), normal);
    {
        // |d.n - exact| <= ed |n|_1 + en |d|_1 + 3 ed en + gamma(3) sum |d_i n_i| (the dot's
        // roundings), with sum |d_i n_i| <= |n|_1 max |d_i|.
        const double en = exactHit.normalError(), ed = ray.context().directionError;
        const glm::dvec3& d = ray.getDirection();
        const double d1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
        const double n1 = std::fabs(normal.x) + std::fabs(normal.y) + std::fabs(normal.z);
        const double dn = glm::dot(d, normal);
        const double bound = roundBoundUp(ed * n1 + en * d1 + 3 * ed * en + gamma(3) * n1 * d1);
        if (dn > bound) return true;
        if (dn < -bound) return false;
    }
    const exact::Vec3* exactNormal = exactHit.normal();
    if (!exactNormal) return backFacing(ray.getDirection(), normal);
    const exact::ExactHit& h = *exactHit.hit();
    return h.field.sign(exact::dot(h.field, h.direction, *exactNormal)) > 0;
}

std::array<uint8_t, 3> Shader::normalBytes(const glm::dvec3& n) {
    return {byteOf(std::fabs(n.x)), byteOf(std::fabs(n.y)), byteOf(std::fabs(n.z))};
}

std::array<uint8_t, 3> Shader::normalBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal, float tmin) const {
    LazyExactHit exactHit(ray, hit, tmin);
    return normalBytes(ray, hit, normal, exactHit);
}

std::array<uint8_t, 3> Shader::normalBytes(const Ray&, const Hit& hit, const glm::dvec3& normal,
                                           LazyExactHit& exactHit) const {
    if (!exactHit.exactShading()) return normalBytes(normal);
    const Object3D* object = hit.getObject();
    const double normalError = exactHit.normalError();
    std::array<int, 3> lo{0, 0, 0}, hi{255, 255, 255};
    bool decided = true;
    {
        for (size_t i = 0; i < 3; ++i) {
            const Bounded v = exactly(255.0) * Bounded{std::fabs(normal[static_cast<int>(i)]), normalError};
            lo[i] = clampedFloor(v.value - v.error);
            hi[i] = clampedFloor(v.value + v.error);
            decided = decided && lo[i] == hi[i];
        }
    }
    if (decided) return {static_cast<uint8_t>(lo[0]), static_cast<uint8_t>(lo[1]), static_cast<uint8_t>(lo[2])};
    const bool constant = object->hasConstantNormal();
    glm::dvec3 unit;
    double unitError = 0.0;
    if (!constant && roundedExactNormal(exactHit, unit, unitError)) {
        decided = true;
        for (size_t i = 0; i < 3; ++i) {
            const Bounded v = exactly(255.0) * Bounded{std::fabs(unit[static_cast<int>(i)]), unitError};
            lo[i] = std::max(lo[i], clampedFloor(v.value - v.error));
            hi[i] = std::min(hi[i], clampedFloor(v.value + v.error));
            decided = decided && lo[i] == hi[i];
        }
        if (decided) return {static_cast<uint8_t>(lo[0]), static_cast<uint8_t>(lo[1]), static_cast<uint8_t>(lo[2])};
    }
    // The last object of this thread first: a plane along an axis asks at every pixel (255 |1|
    // is a boundary), and the shared map's lock would cost each of them.
    thread_local const Shader* lastShader = nullptr;
    thread_local const Object3D* lastObject = nullptr;
    thread_local std::array<uint8_t, 3> lastBytes{};
    if (constant && lastShader == this && lastObject == object) return lastBytes;
    if (constant) {
        const std::lock_guard lock(m_cacheMutex);
        const auto found = m_normalCache.find(object);
        if (found != m_normalCache.end()) {
            lastShader = this;
            lastObject = object;
            lastBytes = found->second;
            return found->second;
        }
    }
    const exact::Vec3* n = exactHit.normal();
    if (!n) return normalBytes(normal);
    // floor(255 |n_i| / |n|) >= m  <=>  255^2 n_i^2 >= m^2 (n . n).
    const exact::Tower& K = exactHit.hit()->field;
    const exact::Number nn = exact::dot(K, *n, *n);
    std::array<uint8_t, 3> out{};
    for (size_t i = 0; i < 3; ++i) {
        if (lo[i] == hi[i]) {
            out[i] = static_cast<uint8_t>(lo[i]);
            continue;
        }
        const exact::Number scaled = K.scale(K.mul((*n)[i], (*n)[i]), exact::Rational(255 * 255));
        out[i] = static_cast<uint8_t>(largestSatisfying(lo[i], hi[i], [&](int m) {
            return m <= 0 || K.sign(K.sub(scaled, K.scale(nn, exact::Rational(m * m)))) >= 0;
        }));
    }
    if (constant) {
        const std::lock_guard lock(m_cacheMutex);
        m_normalCache.emplace(object, out);
        lastShader = this;
        lastObject = object;
        lastBytes = out;
    }
    return out;
}

}  // namespace rt
