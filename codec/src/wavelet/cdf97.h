// Internal: the CDF 9/7 wavelet (the JPEG 2000 irreversible filter) in lifting
// form, with whole-sample symmetric extension, for any signal length.
//
// One level splits a signal of n samples into ceil(n/2) approximation and
// floor(n/2) detail coefficients. A multi-level transform applies the level to
// the approximation band again; its layout is [approx(L) | detail(L) | ... |
// detail(1)], coarsest first, which is the order the stream stores bands in.
#pragma once

#include <vector>

namespace motion::wavelet {

// The largest level count for n samples: floor(log2 n) (0 for n < 2).
int max_levels(int n);

// Sizes of the bands of an L-level transform of n samples, coarsest first:
// [approx(L), detail(L), detail(L-1), ..., detail(1)].
std::vector<int> band_sizes(int n, int levels);

// Forward transform of `x` in place (layout above). `levels` in 0..max_levels(n).
void cdf97_forward(std::vector<double>& x, int levels);

// Inverse of cdf97_forward.
void cdf97_inverse(std::vector<double>& x, int levels);

// One inverse level over x[0..n): [approx | detail] back to n samples.
// `tmp` is scratch space.
void cdf97_inverse_level(double* x, int n, std::vector<double>& tmp);

}  // namespace motion::wavelet
