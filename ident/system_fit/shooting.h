#pragma once
// The residual block of simulation-error fits: one simulated stretch of one experiment (the whole
// record for single shooting, one segment for multiple shooting), as a ceres::CostFunction with a
// dynamic residual count.
//
// Parameter blocks, in this order:
//   0  theta block: scaled entries z_b, theta[map.parameter[b]] = z_b * map.scale[b]; the rest of the
//      extended parameter vector (declared parameters, then sensor offsets) is held at `base`;
//   1  (if start_block) the segment's initial state in state scales: x0_i = s_i * scale_i; without
//      it (the experiment's first segment) the consistent initial state with the experiment's
//      stated states over it (initial_state_of);
//   2  (if next_block)  the next segment's initial state, for the continuity residuals.
// Residuals: for every output sample k (first .. last, or first .. last-1 with a next block) and
// channel j:  r = factor_j (y_hat_j(t_k) + offset_j - y_j(t_k)); then, with a next block,
// c_i = (x_i(t_last) - s_next_i scale_i) / (scale_i * continuity_tolerance).
//
// Evaluation: residuals only -> one double RK4 simulation. With Jacobians -> one RK4 simulation
// with ceres::Jet<double, N>, whose derivative parts are seeded with the columns of blocks 0 and 1
// (N = the next instantiated width >= the column count; ceil(columns / 32) passes beyond 32). The
// continuity residuals' derivative with respect to block 2 is -1/tol on the diagonal, written
// directly. A diverged simulation (integrator guard) leaves the samples before the failure as
// computed and sets every later residual to divergence_residual with a zero Jacobian row, so the
// cost is finite and large and the trust region rejects the step (or returns false with
// reject_divergence).

#include <ceres/ceres.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include "ident/system_fit/system_fit.h"
#include "models/system/rk4.h"
#include "models/system/trajectory.h"

namespace hydroid::system_fit {

/// Block entries -> extended parameter indices and scales.
struct BlockMap {
  std::vector<std::size_t> parameter;
  std::vector<double> scale;
  std::size_t size() const { return parameter.size(); }
};

struct ShootingSettings {
  Rk4Options rk4;                     ///< max_step and divergence_factor (record_states set per block)
  double continuity_tolerance = 1e-4;
  double divergence_residual = 1e3;
  bool reject_divergence = false;
};

/// Evaluation counts and times of all blocks of one fit (single-threaded solve).
struct EvaluationCounters {
  long double_runs = 0;
  long jet_runs = 0;  ///< Jacobian evaluations (each may be several passes)
  long jet_passes = 0;
  double double_seconds = 0.0;
  double jet_seconds = 0.0;
  int jet_width = 0;             ///< widest Jet used
  double bytes_per_sample = 0.0;  ///< largest Jet trajectory memory per sample
  long diverged = 0;  ///< evaluations whose simulation diverged
};

/// Instantiated Jet widths.
inline constexpr std::array<int, 8> kJetWidths = {2, 4, 6, 8, 12, 16, 24, 32};
/// The smallest instantiated width >= columns (the largest if none).
inline int jet_width_for(int columns) {
  for (int w : kJetWidths)
    if (w >= columns) return w;
  return kJetWidths.back();
}

/// Calls f(std::integral_constant<int, W>{}) for the width W = jet_width_for(columns).
template <typename F>
decltype(auto) with_jet_width(int columns, F&& f) {
  switch (jet_width_for(columns)) {
    case 2: return f(std::integral_constant<int, 2>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 8: return f(std::integral_constant<int, 8>{});
    case 12: return f(std::integral_constant<int, 12>{});
    case 16: return f(std::integral_constant<int, 16>{});
    case 24: return f(std::integral_constant<int, 24>{});
    default: return f(std::integral_constant<int, 32>{});
  }
}

/// The state a simulation of `data` starts from: the system's consistent initial state at the
/// first sample with the experiment's stated states ("initial_state") over it. `system` must be the
/// instance of data.mode.
template <typename S, typename T>
void initial_state_of(const S& system, const PreparedExperiment& data, const T* theta, const InputSource<T>& inputs,
                      T* state) {
  system.initial_state(T(data.time.front()), theta, inputs, state);
  for (const auto& [index, value] : data.initial_state) state[index] = T(value);
}

template <typename S>
class ShootingCost final : public ceres::CostFunction {
 public:
  /// Samples first..last (inclusive) of `data` are simulated by `system`, the instance of data.mode.
  /// `base` is the extended parameter vector (declared + offsets) at which entries outside the block
  /// are held. References must outlive the cost function.
  ShootingCost(const S& system, const PreparedExperiment& data, std::size_t first, std::size_t last, bool start_block,
               bool next_block, const std::vector<double>& base, const BlockMap& map, const ShootingSettings& settings,
               EvaluationCounters* counters);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  std::size_t output_samples() const { return output_samples_; }
  /// Simulates at the given block values with doubles; residuals written (for diagnostics).
  bool residuals_at(const double* z, const double* start, const double* next, double* residuals) const {
    std::array<const double*, 3> blocks{z, start, next};
    std::vector<const double*> p;
    p.push_back(blocks[0]);
    if (start_block_) p.push_back(blocks[1]);
    if (next_block_) p.push_back(blocks[2]);
    return Evaluate(p.data(), residuals, nullptr);
  }

 private:
  template <typename T>
  SimulationStatus run(const T* theta, const T* x0, Trajectory<T>* out) const;
  /// Fills residuals (T) from a trajectory; returns false if the simulation was incomplete.
  template <typename T>
  bool fill(const Trajectory<T>& trajectory, const T* theta, const double* next, T* r) const;
  template <int N>
  bool evaluate_jets(double const* const* parameters, double* residuals, double** jacobians) const;

  const S& system_;
  const PreparedExperiment& data_;
  std::size_t first_, last_;
  bool start_block_, next_block_;
  const std::vector<double>& base_;
  const BlockMap& map_;
  ShootingSettings settings_;
  EvaluationCounters* counters_;
  std::vector<double> times_;
  std::vector<double> state_scale_;
  std::size_t output_samples_ = 0;
  std::size_t n_states_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename S>
ShootingCost<S>::ShootingCost(const S& system, const PreparedExperiment& data, std::size_t first, std::size_t last,
                              bool start_block, bool next_block, const std::vector<double>& base, const BlockMap& map,
                              const ShootingSettings& settings, EvaluationCounters* counters)
    : system_(system),
      data_(data),
      first_(first),
      last_(last),
      start_block_(start_block),
      next_block_(next_block),
      base_(base),
      map_(map),
      settings_(settings),
      counters_(counters) {
  const SystemDeclaration& d = S::declaration();
  n_states_ = d.states.size();
  for (const auto& s : d.states) state_scale_.push_back(s.scale);
  times_.assign(data.time.begin() + static_cast<std::ptrdiff_t>(first),
                data.time.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  output_samples_ = (last - first + 1) - (next_block ? 1 : 0);
  settings_.rk4.record_states = next_block;
  set_num_residuals(static_cast<int>(output_samples_ * data.channels.size() + (next_block ? n_states_ : 0)));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(map.size()));
  if (start_block) mutable_parameter_block_sizes()->push_back(static_cast<int>(n_states_));
  if (next_block) mutable_parameter_block_sizes()->push_back(static_cast<int>(n_states_));
}

template <typename S>
template <typename T>
SimulationStatus ShootingCost<S>::run(const T* theta, const T* x0, Trajectory<T>* out) const {
  const InputSource<T> inputs(data_.inputs);
  if (x0 == nullptr && first_ == 0 && !data_.initial_state.empty()) {
    // The first segment of an experiment with stated initial states.
    std::vector<T> stated(n_states_);
    initial_state_of(system_, data_, theta, inputs, stated.data());
    return simulate_rk4(system_, theta, inputs, times_, settings_.rk4, out, stated.data());
  }
  return simulate_rk4(system_, theta, inputs, times_, settings_.rk4, out, x0);
}

template <typename S>
template <typename T>
bool ShootingCost<S>::fill(const Trajectory<T>& trajectory, const T* theta, const double* next, T* r) const {
  const std::size_t written = trajectory.samples();
  const std::size_t n_ch = data_.channels.size();
  const T penalty(settings_.divergence_residual);
  for (std::size_t j = 0; j < n_ch; ++j) {
    const Channel& c = data_.channels[j];
    predict_channel(trajectory, c, theta, data_.time, first_, [&](std::size_t k, const T& y) {
      if (k < output_samples_) r[k * n_ch + j] = (y - T(c.measured[first_ + k])) * T(c.factor);
    });
    for (std::size_t k = written; k < output_samples_; ++k) r[k * n_ch + j] = penalty;
  }
  const bool complete = written == times_.size();
  if (next_block_) {
    T* c = r + output_samples_ * n_ch;
    for (std::size_t i = 0; i < n_states_; ++i) {
      if (complete) {
        const T& x_end = trajectory.state(written - 1, i);
        c[i] = (x_end - T(next[i] * state_scale_[i])) / T(state_scale_[i] * settings_.continuity_tolerance);
      } else {
        c[i] = penalty;
      }
    }
  }
  return complete;
}

template <typename S>
bool ShootingCost<S>::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const bool want_jacobian =
      jacobians != nullptr && (jacobians[0] != nullptr || (start_block_ && jacobians[1] != nullptr) ||
                               (next_block_ && jacobians[start_block_ ? 2 : 1] != nullptr));
  if (want_jacobian) {
    int columns = 0;
    if (jacobians[0] != nullptr) columns += static_cast<int>(map_.size());
    if (start_block_ && jacobians[1] != nullptr) columns += static_cast<int>(n_states_);
    const auto begin = std::chrono::steady_clock::now();
    const bool ok = with_jet_width(std::max(columns, 1), [&](auto width) {
      return evaluate_jets<decltype(width)::value>(parameters, residuals, jacobians);
    });
    if (counters_ != nullptr) {
      counters_->jet_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      ++counters_->jet_runs;
    }
    return ok;
  }
  const auto begin = std::chrono::steady_clock::now();
  std::vector<double> theta = base_;
  for (std::size_t b = 0; b < map_.size(); ++b) theta[map_.parameter[b]] = parameters[0][b] * map_.scale[b];
  std::vector<double> x0;
  if (start_block_) {
    x0.resize(n_states_);
    for (std::size_t i = 0; i < n_states_; ++i) x0[i] = parameters[1][i] * state_scale_[i];
  }
  Trajectory<double> trajectory;
  run(theta.data(), start_block_ ? x0.data() : nullptr, &trajectory);
  const double* next = next_block_ ? parameters[start_block_ ? 2 : 1] : nullptr;
  const bool complete = fill(trajectory, theta.data(), next, residuals);
  if (counters_ != nullptr) {
    counters_->double_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    ++counters_->double_runs;
    if (!complete) ++counters_->diverged;
  }
  return complete || !settings_.reject_divergence;
}

template <typename S>
template <int N>
bool ShootingCost<S>::evaluate_jets(double const* const* parameters, double* residuals, double** jacobians) const {
  using Jet = ceres::Jet<double, N>;
  const int m = num_residuals();
  const std::size_t n_block = map_.size();
  const bool d_theta = jacobians[0] != nullptr;
  const bool d_start = start_block_ && jacobians[1] != nullptr;
  double* j_next = next_block_ ? jacobians[start_block_ ? 2 : 1] : nullptr;
  const double* next = next_block_ ? parameters[start_block_ ? 2 : 1] : nullptr;
  if (d_theta) std::fill(jacobians[0], jacobians[0] + static_cast<std::size_t>(m) * n_block, 0.0);
  if (d_start) std::fill(jacobians[1], jacobians[1] + static_cast<std::size_t>(m) * n_states_, 0.0);
  if (j_next != nullptr) std::fill(j_next, j_next + static_cast<std::size_t>(m) * n_states_, 0.0);

  // Differentiated columns: (block, entry).
  std::vector<std::pair<int, std::size_t>> columns;
  if (d_theta)
    for (std::size_t b = 0; b < n_block; ++b) columns.emplace_back(0, b);
  if (d_start)
    for (std::size_t i = 0; i < n_states_; ++i) columns.emplace_back(1, i);
  const std::size_t passes = columns.empty() ? 1 : (columns.size() + N - 1) / N;

  std::vector<Jet> theta(base_.size()), x0(start_block_ ? n_states_ : 0), r(static_cast<std::size_t>(m));
  bool complete = true;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    for (std::size_t i = 0; i < base_.size(); ++i) theta[i] = Jet(base_[i]);
    for (std::size_t b = 0; b < n_block; ++b) theta[map_.parameter[b]] = Jet(parameters[0][b] * map_.scale[b]);
    for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = Jet(parameters[1][i] * state_scale_[i]);
    const std::size_t from = pass * N, to = std::min(columns.size(), from + N);
    for (std::size_t c = from; c < to; ++c) {
      const auto [block, entry] = columns[c];
      const int slot = static_cast<int>(c - from);
      if (block == 0)
        theta[map_.parameter[entry]].v[slot] = map_.scale[entry];
      else
        x0[entry].v[slot] = state_scale_[entry];
    }
    Trajectory<Jet> trajectory;
    run(theta.data(), start_block_ ? x0.data() : nullptr, &trajectory);
    if (counters_ != nullptr && trajectory.samples() > 0) {
      counters_->jet_width = std::max(counters_->jet_width, N);
      counters_->bytes_per_sample = std::max(
          counters_->bytes_per_sample,
          static_cast<double>((trajectory.outputs.capacity() + trajectory.states.capacity()) * sizeof(Jet)) /
              static_cast<double>(trajectory.samples()));
    }
    complete = fill(trajectory, theta.data(), next, r.data());
    if (counters_ != nullptr) ++counters_->jet_passes;
    for (int row = 0; row < m; ++row) {
      if (pass == 0) residuals[row] = r[static_cast<std::size_t>(row)].a;
      for (std::size_t c = from; c < to; ++c) {
        const auto [block, entry] = columns[c];
        const double d = r[static_cast<std::size_t>(row)].v[static_cast<int>(c - from)];
        if (block == 0)
          jacobians[0][static_cast<std::size_t>(row) * n_block + entry] = d;
        else
          jacobians[1][static_cast<std::size_t>(row) * n_states_ + entry] = d;
      }
    }
  }
  if (j_next != nullptr && complete) {
    const std::size_t row0 = output_samples_ * data_.channels.size();
    for (std::size_t i = 0; i < n_states_; ++i)
      j_next[(row0 + i) * n_states_ + i] = -1.0 / settings_.continuity_tolerance;
  }
  if (!complete && counters_ != nullptr) ++counters_->diverged;
  return complete || !settings_.reject_divergence;
}

}  // namespace hydroid::system_fit
