#pragma once
// Image differences: RMSE and PSNR over the RGB values, for comparing renders with references.

#include "core/image/image.h"

namespace pips {

/// Root mean square of the differences between all RGB values of a and b (extra channels are not
/// compared), accumulated in double. 0 for two empty images. A NaN in either image makes the
/// result NaN, and so does an infinity in both at the same place (inf - inf); an infinity in one
/// only makes it +infinity. Throws pips::Error("cannot compare images of different sizes: 4x3 and
/// 5x3") when the sizes differ.
double rmse(const Image& a, const Image& b);

/// Peak signal-to-noise ratio in dB, 10 log10(peak^2 / MSE) with the MSE of rmse: +infinity for
/// identical images, NaN where rmse is NaN, -infinity where it is infinite. peak must be positive
/// and finite (pips::Error otherwise).
double psnr(const Image& a, const Image& b, double peak = 1.0);

} // namespace pips
