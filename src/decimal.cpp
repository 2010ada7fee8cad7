#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <deque>
#include <limits>
#include <mutex>

#include "raytracer/scene_number.h"

namespace rt {
namespace {

// Decimals with more than 18 significant digits are rare; their digits live here, appended
// under a lock while parsing and only read afterwards. A deque never moves its elements.
struct LongDecimalStore {
    std::mutex mutex;
    std::deque<std::string> digits;
};

LongDecimalStore& longDecimalStore() {
    static LongDecimalStore store;
    return store;
}

constexpr int kMaxInlineDigits = 18;  // 10^18 < 2^63

}  // namespace

ExactValue ExactValue::fromDouble(double value) {
    ExactValue v;
    v.m_kind = Kind::Binary;
    v.m_significand = std::bit_cast<int64_t>(value);
    return v;
}

ExactValue ExactValue::fromDecimal(int64_t significand, int32_t exponent) {
    ExactValue v;
    v.m_kind = Kind::Decimal;
    v.m_significand = significand;
    v.m_exponent = exponent;
    return v;
}

ExactValue ExactValue::fromLongDecimal(bool negative, std::string digits, int32_t exponent) {
    auto& store = longDecimalStore();
    std::lock_guard lock(store.mutex);
    std::string signedDigits = negative ? "-" : "";
    signedDigits += digits;
    store.digits.push_back(std::move(signedDigits));
    ExactValue v;
    v.m_kind = Kind::LongDecimal;
    v.m_significand = static_cast<int64_t>(store.digits.size() - 1);
    v.m_exponent = exponent;
    return v;
}

double ExactValue::binaryValue() const { return std::bit_cast<double>(m_significand); }

const std::string& ExactValue::longDigits() const {
    auto& store = longDecimalStore();
    std::lock_guard lock(store.mutex);
    return store.digits[static_cast<size_t>(m_significand)];
}

NumberStatus parseSceneNumber(std::string_view text, SceneNumber& out) {
    // Syntax first, collecting the significant digits and the decimal exponent exactly.
    size_t pos = 0;
    bool negative = false;
    if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
        negative = text[pos] == '-';
        ++pos;
    }
    std::string digits;  // without leading zeros
    int64_t exponent = 0;
    bool anyDigit = false;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
        anyDigit = true;
        if (!(digits.empty() && text[pos] == '0')) digits.push_back(text[pos]);
        ++pos;
    }
    if (pos < text.size() && text[pos] == '.') {
        ++pos;
        while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
            anyDigit = true;
            if (!(digits.empty() && text[pos] == '0')) digits.push_back(text[pos]);
            if (!digits.empty() || text[pos] == '0') --exponent;
            ++pos;
        }
    }
    if (!anyDigit) return NumberStatus::NotANumber;
    if (pos < text.size() && (text[pos] == 'e' || text[pos] == 'E')) {
        ++pos;
        bool expNegative = false;
        if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
            expNegative = text[pos] == '-';
            ++pos;
        }
        if (pos == text.size()) return NumberStatus::NotANumber;
        int64_t e = 0;
        while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
            // Saturate: anything this large is out of range anyway.
            e = std::min<int64_t>(e * 10 + (text[pos] - '0'), 1'000'000'000);
            ++pos;
        }
        exponent += expNegative ? -e : e;
    }
    if (pos != text.size()) return NumberStatus::NotANumber;

    // Trailing zeros of the significand belong in the exponent.
    while (!digits.empty() && digits.back() == '0') {
        digits.pop_back();
        ++exponent;
    }
    if (digits.empty()) {
        out = SceneNumber(negative ? -0.0 : 0.0, ExactValue::fromDecimal(0, 0));
        return NumberStatus::Ok;
    }
    // The magnitude is in [10^(exponent + n - 1), 10^(exponent + n)).
    const int64_t magnitude = exponent + static_cast<int64_t>(digits.size());
    if (magnitude > 309) return NumberStatus::OutOfRange;
    if (magnitude < -306) return NumberStatus::OutOfRange;

    // The nearest double: from_chars rounds correctly.
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    (void)end;
    if (text[0] == '+') {  // from_chars takes no '+'
        const auto r = std::from_chars(text.data() + 1, text.data() + text.size(), value);
        if (r.ec != std::errc()) return NumberStatus::OutOfRange;
    } else if (ec != std::errc()) {
        return NumberStatus::OutOfRange;
    }
    if (!std::isfinite(value) || std::fabs(value) < std::numeric_limits<double>::min())
        return NumberStatus::OutOfRange;

    ExactValue exact;
    if (digits.size() <= static_cast<size_t>(kMaxInlineDigits)) {
        int64_t significand = 0;
        for (char c : digits) significand = significand * 10 + (c - '0');
        exact = ExactValue::fromDecimal(negative ? -significand : significand,
                                        static_cast<int32_t>(exponent));
    } else {
        exact = ExactValue::fromLongDecimal(negative, std::move(digits),
                                            static_cast<int32_t>(exponent));
    }
    out = SceneNumber(value, exact);
    return NumberStatus::Ok;
}

}  // namespace rt
