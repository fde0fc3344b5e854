#include "shaker/continuum/spectral_fft.hpp"

#include <fftw3.h>

#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace shaker::continuum {

namespace {
// FFTW's planner (plan creation and destruction) is not thread-safe; only fftw_execute is.
// Solvers run on several threads at once (a diagram's cells), so planning is serialized.
std::mutex planner;
}  // namespace

RealFft::RealFft(std::size_t n) : n_(n) {
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("FFT size " + std::to_string(n) + " is not even and >= 2");
  real_ = fftw_alloc_real(n);
  // std::complex<double> has the layout of fftw_complex (double[2]).
  complex_ = reinterpret_cast<std::complex<double>*>(fftw_alloc_complex(n / 2 + 1));
  if (real_ == nullptr || complex_ == nullptr) {
    fftw_free(real_);
    fftw_free(complex_);
    throw std::bad_alloc();
  }
  auto* c = reinterpret_cast<fftw_complex*>(complex_);
  std::lock_guard lock(planner);
  forward_plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(n), real_, c, FFTW_ESTIMATE);
  inverse_plan_ = fftw_plan_dft_c2r_1d(static_cast<int>(n), c, real_, FFTW_ESTIMATE);
  for (std::size_t i = 0; i < n; ++i) real_[i] = 0;
  for (std::size_t i = 0; i <= n / 2; ++i) complex_[i] = 0;
}

RealFft::~RealFft() {
  std::lock_guard lock(planner);
  if (forward_plan_ != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(forward_plan_));
  if (inverse_plan_ != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(inverse_plan_));
  fftw_free(real_);
  fftw_free(complex_);
}

void RealFft::forward() { fftw_execute(static_cast<fftw_plan>(forward_plan_)); }
void RealFft::inverse() { fftw_execute(static_cast<fftw_plan>(inverse_plan_)); }

}  // namespace shaker::continuum
