#include "core/image/metrics.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace pips {

namespace {

std::string size_of(const Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

double mean_squared_error(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("cannot compare images of different sizes: " + size_of(a) + " and " +
                    size_of(b));
    if (a.rgb.size() != a.pixel_count() * 3 || b.rgb.size() != b.pixel_count() * 3)
        throw Error("cannot compare images whose RGB data does not match their size " + size_of(a));
    if (a.rgb.empty()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        const double d = double(a.rgb[i]) - double(b.rgb[i]);
        sum += d * d;
    }
    return sum / double(a.rgb.size());
}

} // namespace

double rmse(const Image& a, const Image& b) {
    return std::sqrt(mean_squared_error(a, b));
}

double psnr(const Image& a, const Image& b, double peak) {
    if (!(peak > 0.0) || std::isinf(peak))
        throw Error("psnr: the peak value must be positive and finite, not " +
                    std::to_string(peak));
    const double mse = mean_squared_error(a, b);
    if (mse == 0.0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(peak * peak / mse);
}

} // namespace pips
