#pragma once
// Sets every field of any IDL type to a distinct non-default value, through visit_fields, so a
// round trip compares whole samples rather than the fields a test happened to think of.

#include <string>
#include <type_traits>

#include "tritonz/runtime/message_codec.hpp"

namespace tritonz::testing {

struct SampleFiller {
    int counter = 1;

    template <class F> void operator()(std::string_view, F& value) { fill(value); }
    // A ranged integer (a calibration level 0..3) gets a distinct value inside its range.
    template <class F> void operator()(std::string_view, F& value, Range range) {
        if constexpr (std::is_integral_v<F> && !std::is_same_v<F, bool>) {
            const auto span = static_cast<long long>(range.max - range.min) + 1;
            value = static_cast<F>(static_cast<long long>(range.min) + counter++ % span);
        } else {
            fill(value);
        }
    }

    template <class F> void fill(F& value) {
        using namespace codec_detail;
        const int n = counter++;
        if constexpr (std::is_same_v<F, bool>) {
            value = true;
        } else if constexpr (std::is_enum_v<F>) {
            value = static_cast<F>(enum_names(F{}).size() - 1);
        } else if constexpr (std::is_floating_point_v<F>) {
            value = static_cast<F>(n) / static_cast<F>(1000);  // inside every [-1, 1] and [0, 1] range
        } else if constexpr (std::is_arithmetic_v<F>) {
            value = static_cast<F>(n);
        } else if constexpr (is_text_v<F>) {
            value = std::string("s") + std::to_string(n);
        } else if constexpr (std::is_same_v<F, std::vector<std::uint8_t>>) {
            value = {1, 2, 3, static_cast<std::uint8_t>(n)};
        } else if constexpr (is_vector<F>::value) {
            value.resize(2);
            for (auto& item : value) {
                fill(item);
            }
        } else if constexpr (is_array<F>::value) {
            for (auto& item : value) {
                fill(item);
            }
        } else {
            visit_fields(*this, value);
        }
    }
};

template <class T> T filled() {
    T sample;
    SampleFiller f;
    visit_fields(f, sample);
    return sample;
}

}  // namespace tritonz::testing
