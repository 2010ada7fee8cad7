#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <deque>
#include <limits>
#include <mutex>
#include <string>
#include <unordered_map>

#include <gmpxx.h>

#include "raytracer/scene_number.h"

namespace rt {
namespace {

// Decimals with more than 18 significant digits are rare; their digits live here, appended
// under a lock while parsing and only read afterwards. A deque never moves its elements, so
// the index can key on views of them. Equal digit strings share one entry: that keeps the
// representation canonical (and the store from growing with repeats).
struct LongDecimalStore {
    std::mutex mutex;
    std::deque<std::string> digits;
    std::unordered_map<std::string_view, int64_t> index;
};

LongDecimalStore& longDecimalStore() {
    static LongDecimalStore store;
    return store;
}

constexpr int kMaxInlineDigits = 18;  // 10^18 < 2^63

}  // namespace

ExactValue ExactValue::fromDouble(double value) {
    if (!std::isfinite(value)) {
        ExactValue v;
        v.m_kind = Kind::Binary;
        v.m_significand = std::bit_cast<int64_t>(value);
        return v;
    }
    if (value == 0) return fromDecimal(0, 0);
    // value = m 2^e with m an odd integer; m 2^e for e >= 0, m 5^-e 10^e for e < 0, in
    // decimal digits: its exact value.
    int e = 0;
    const double fraction = std::frexp(std::fabs(value), &e);
    auto m = static_cast<int64_t>(std::ldexp(fraction, 53));  // exact: 53 bits
    e -= 53;
    while ((m & 1) == 0) {
        m >>= 1;
        ++e;
    }
    mpz_class digits(static_cast<long>(m));
    int32_t exponent = 0;
    if (e >= 0) {
        digits <<= static_cast<mp_bitcnt_t>(e);
    } else {
        mpz_class five;
        mpz_ui_pow_ui(five.get_mpz_t(), 5, static_cast<unsigned long>(-e));
        digits *= five;
        exponent = e;
    }
    return fromLongDecimal(value < 0, digits.get_str(), exponent);
}

ExactValue ExactValue::fromDecimal(int64_t significand, int32_t exponent) {
    ExactValue v;
    v.m_kind = Kind::Decimal;
    if (significand == 0) return v;  // zero is 0 * 10^0, whatever its exponent
    while (significand % 10 == 0) {
        significand /= 10;
        ++exponent;
    }
    v.m_significand = significand;
    v.m_exponent = exponent;
    return v;
}

ExactValue ExactValue::fromLongDecimal(bool negative, std::string digits, int32_t exponent) {
    // Canonical: no leading or trailing zeros; 18 digits or fewer go inline.
    const size_t first = std::min(digits.find_first_not_of('0'), digits.size());
    digits.erase(0, first);
    const size_t last = digits.find_last_not_of('0');
    if (last == std::string::npos) return fromDecimal(0, 0);
    exponent += static_cast<int32_t>(digits.size() - 1 - last);
    digits.resize(last + 1);
    if (digits.size() <= static_cast<size_t>(kMaxInlineDigits)) {
        int64_t significand = 0;
        for (const char c : digits) significand = significand * 10 + (c - '0');
        return fromDecimal(negative ? -significand : significand, exponent);
    }
    auto& store = longDecimalStore();
    std::string signedDigits = negative ? "-" : "";
    signedDigits += digits;
    ExactValue v;
    v.m_kind = Kind::LongDecimal;
    v.m_exponent = exponent;
    std::lock_guard lock(store.mutex);
    if (const auto known = store.index.find(signedDigits); known != store.index.end()) {
        v.m_significand = known->second;
        return v;
    }
    store.digits.push_back(std::move(signedDigits));
    v.m_significand = static_cast<int64_t>(store.digits.size() - 1);
    store.index.emplace(store.digits.back(), v.m_significand);
    return v;
}

ExactValue ExactValue::shortestDecimalOf(double value) {
    char text[32];
    const auto written = std::to_chars(text, text + sizeof text, value);
    SceneNumber number;
    if (written.ec != std::errc() ||
        parseSceneNumber(std::string_view(text, static_cast<size_t>(written.ptr - text)), number) != NumberStatus::Ok)
        return fromDouble(value);  // not reached for a finite, normal double
    return number.exact;
}

bool isShortestDecimal(const SceneNumber& number) {
    const ExactValue& e = number.exact;
    if (e.kind() != ExactValue::Kind::Decimal) return false;
    if (e.significand() == 0) return number.value == 0;
    constexpr int64_t kFifteenDigits = 1'000'000'000'000'000;
    const int64_t s = e.significand() < 0 ? -e.significand() : e.significand();
    if (s >= kFifteenDigits || e.exponent() < -22 || e.exponent() > 22) return false;
    // Clinger's fast path again (both factors exact): the double nearest the decimal.
    const double sig = static_cast<double>(e.significand());
    const double nearest = e.exponent() >= 0 ? sig * kExactPowersOfTen[e.exponent()] : sig / kExactPowersOfTen[-e.exponent()];
    return nearest == number.value;
}

double ExactValue::binaryValue() const { return std::bit_cast<double>(m_significand); }

const std::string& ExactValue::longDigits() const {
    auto& store = longDecimalStore();
    std::lock_guard lock(store.mutex);
    return store.digits[static_cast<size_t>(m_significand)];
}

NumberStatus parseSceneNumber(std::string_view text, SceneNumber& out) {
    // One pass: syntax, the significand (up to 18 significant digits, else the long form) and
    // the decimal exponent, so that value = significand * 10^exponent exactly. No allocation
    // on this path, which runs millions of times for a large scene.
    const char* p = text.data();
    const char* const end = p + text.size();
    bool negative = false;
    if (p != end && (*p == '+' || *p == '-')) negative = *p++ == '-';
    const char* const unsignedBegin = p;
    int64_t significand = 0;
    int64_t significantDigits = 0;  // counted from the first non-zero digit
    int64_t exponent = 0;
    bool anyDigit = false;
    bool seenPoint = false;
    for (; p != end; ++p) {
        const char c = *p;
        if (c >= '0' && c <= '9') {
            anyDigit = true;
            if (seenPoint) --exponent;
            if (significantDigits == 0 && c == '0') continue;  // a leading zero
            if (significantDigits < kMaxInlineDigits) significand = significand * 10 + (c - '0');
            ++significantDigits;
        } else if (c == '.' && !seenPoint) {
            seenPoint = true;
        } else {
            break;
        }
    }
    if (!anyDigit) return NumberStatus::NotANumber;
    const char* const mantissaEnd = p;
    if (p != end && (*p == 'e' || *p == 'E')) {
        ++p;
        bool expNegative = false;
        if (p != end && (*p == '+' || *p == '-')) expNegative = *p++ == '-';
        if (p == end || *p < '0' || *p > '9') return NumberStatus::NotANumber;
        int64_t e = 0;
        for (; p != end && *p >= '0' && *p <= '9'; ++p)
            e = std::min<int64_t>(e * 10 + (*p - '0'), 1'000'000'000);  // saturates: out of range
        exponent += expNegative ? -e : e;
    }
    if (p != end) return NumberStatus::NotANumber;
    if (significantDigits == 0) {
        out = SceneNumber(negative ? -0.0 : 0.0, ExactValue::fromDecimal(0, 0));
        return NumberStatus::Ok;
    }
    if (significantDigits > kMaxSignificantDigits) return NumberStatus::TooManyDigits;
    // value = (all significant digits) * 10^exponent, exponent that of the last digit
    // written; its magnitude is in [10^(exponent + n - 1), 10^(exponent + n)) for n
    // significant digits.
    const int64_t magnitude = exponent + significantDigits;
    // Far out of range: refuse before any arithmetic (the exponent may be huge). Nearer the
    // limits, the check of the rounded double below decides.
    if (magnitude > 310 || magnitude < -310) return NumberStatus::OutOfRange;
    double value = 0.0;
    ExactValue exact;
    if (significantDigits <= kMaxInlineDigits) {
        exact = ExactValue::fromDecimal(negative ? -significand : significand,
                                        static_cast<int32_t>(exponent));
        // Clinger's fast path: a significand below 2^53 and a power of ten up to 10^22 are
        // both exact doubles, so one multiplication or division rounds correctly.
        if (significand < (int64_t{1} << 53) && exponent >= -22 && exponent <= 22) {
            const double sig = static_cast<double>(significand);
            value = exponent >= 0 ? sig * kExactPowersOfTen[exponent] : sig / kExactPowersOfTen[-exponent];
        } else if (std::from_chars(unsignedBegin, end, value).ec != std::errc()) {
            return NumberStatus::OutOfRange;
        }
    } else {
        // The long form keeps every significant digit as text.
        std::string digits;
        for (const char* q = unsignedBegin; q != mantissaEnd; ++q)
            if (*q >= '0' && *q <= '9' && !(digits.empty() && *q == '0')) digits.push_back(*q);
        if (std::from_chars(unsignedBegin, end, value).ec != std::errc()) return NumberStatus::OutOfRange;
        exact = ExactValue::fromLongDecimal(negative, std::move(digits), static_cast<int32_t>(exponent));
    }
    if (negative) value = -value;
    if (!std::isfinite(value) || std::fabs(value) < std::numeric_limits<double>::min())
        return NumberStatus::OutOfRange;
    out = SceneNumber(value, exact);
    return NumberStatus::Ok;
}

}  // namespace rt
