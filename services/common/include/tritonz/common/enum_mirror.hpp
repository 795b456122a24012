#pragma once
// Logic libraries keep their own enums (no DDS types in them) that mirror IDL enums value for
// value. Each mirror is stated once, as a list of pairs, and checked at compile time:
//
//     constexpr std::array kSourcePairs{std::pair{Source::None, msg::PILOT_SOURCE_NONE}, ...};
//     static_assert(enum_mirrors(kSourcePairs, msg::kPilotSourceNames.size()));
//
// which fails when a pair's values differ, the pairs are not 0, 1, 2... in order, or the IDL
// enum has more or fewer enumerators than the pairs. After that, mirror<To>(v) is a plain cast.

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace tritonz {

template <class A, class B, std::size_t N>
constexpr bool enum_mirrors(const std::array<std::pair<A, B>, N>& pairs, std::size_t idl_count) {
    if (N != idl_count) {
        return false;
    }
    for (std::size_t i = 0; i < N; ++i) {
        const auto a = static_cast<long long>(pairs[i].first);
        const auto b = static_cast<long long>(pairs[i].second);
        if (a != b || a != static_cast<long long>(i)) {
            return false;
        }
    }
    return true;
}

template <class To, class From>
constexpr To mirror(From value) {
    static_assert(std::is_enum_v<To> && std::is_enum_v<From>);
    return static_cast<To>(static_cast<long long>(value));
}

// True when `value` is one of the first `count` enumerators: values from the wire may be anything.
template <class E>
constexpr bool enum_in_range(E value, std::size_t count) {
    const auto v = static_cast<long long>(value);
    return v >= 0 && static_cast<std::size_t>(v) < count;
}

}  // namespace tritonz
