#pragma once
// One real-to-complex FFT of a fixed size (FFTW), with its own aligned buffers. Plans are
// made with FFTW_ESTIMATE, which picks the same algorithm on every run (FFTW_MEASURE
// times candidates and may pick another one, changing the last bits of the results), so
// the same input gives the same bits.
#include <complex>
#include <cstddef>
#include <span>

namespace shaker::continuum {

class RealFft {
 public:
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  // n values on the grid, and the n / 2 + 1 coefficients of the non-negative wavenumbers.
  std::span<double> values() { return {real_, n_}; }
  std::span<std::complex<double>> spectrum() { return {complex_, n_ / 2 + 1}; }
  // spectrum = sum_m values[m] exp(-2 pi i n m / size) (unnormalized).
  void forward();
  // values[m] = sum over all n of spectrum[n] exp(2 pi i n m / size), the negative n
  // being the conjugates (unnormalized). Overwrites the spectrum.
  void inverse();

 private:
  std::size_t n_;
  double* real_ = nullptr;
  std::complex<double>* complex_ = nullptr;
  void* forward_plan_ = nullptr;
  void* inverse_plan_ = nullptr;
};

}  // namespace shaker::continuum
