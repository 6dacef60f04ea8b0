#pragma once
// Residual whiteness tests (Ljung, System Identification, 2nd ed., sec. 16.6): the normalised
// autocorrelation of the residual and its cross-correlation with an input. For a model that has
// captured the dynamics, both stay inside ±z/sqrt(N) (z = 2.576 for 99 %) at all lags k != 0.
//
// These live in ident/report/ because ident/quality/ had no such functions when the report was
// written; if ident/quality/ gains them, the report should call those instead.

#include <vector>

namespace hydroid {

/// r_ee(k) = c_ee(k) / c_ee(0) for k = 0..max_lag, with the biased estimate
/// c_ee(k) = (1/N) Σ_{t=0}^{N-1-k} (e_t - ē)(e_{t+k} - ē). r_ee(0) = 1; lags >= N give 0.
/// A constant (zero-variance) residual gives all zeros. Result has max_lag + 1 entries.
std::vector<double> normalised_autocorrelation(const std::vector<double>& e, int max_lag);

/// r_eu(k) = c_eu(k) / sqrt(c_ee(0) c_uu(0)) for k = -max_lag..max_lag, with
/// c_eu(k) = (1/N) Σ_t (e_{t+k} - ē)(u_t - ū) over the t where both indices exist. Positive k: the
/// residual k samples after the input (unmodelled dynamics from u to e show at k > 0; feedback at
/// k < 0). A constant e or u gives all zeros. Requires e.size() == u.size(); 2·max_lag + 1 entries.
std::vector<double> normalised_cross_correlation(const std::vector<double>& e,
                                                 const std::vector<double>& u, int max_lag);

}  // namespace hydroid
