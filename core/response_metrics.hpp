#pragma once
// Response metrics of a tracking task (paper Fig. 4 and its numbers): rise time and settling
// time of a step, RMS error of a tracked signal. Inputs are sampled signals with increasing
// times; crossing times are linearly interpolated between samples.

#include <optional>
#include <vector>

namespace nsq::core {

struct StepResponseOptions {
  double rise_low = 0.1;      ///< lower rise threshold, fraction of the amplitude
  double rise_high = 0.9;     ///< upper rise threshold, fraction of the amplitude
  double settle_band = 0.02;  ///< settling band half-width, fraction of |amplitude|
};

/// Rise time (s): from the first time y reaches rise_low · amplitude to the first time it
/// reaches rise_high · amplitude, both at or after `start` (for a negative amplitude "reaches"
/// means from above). nullopt if y never reaches the upper threshold or the amplitude is 0.
/// Precondition: t and y have the same size, t increasing.
std::optional<double> rise_time(const std::vector<double>& t, const std::vector<double>& y,
                                double start, double amplitude,
                                const StepResponseOptions& options = {});

/// Settling time (s) after `start`: the last time |y − amplitude| leaves the band
/// settle_band · |amplitude| (interpolated), minus `start`; 0 if it is inside the band
/// throughout; nullopt if the last sample is outside the band or the amplitude is 0.
std::optional<double> settling_time(const std::vector<double>& t, const std::vector<double>& y,
                                    double start, double amplitude,
                                    const StepResponseOptions& options = {});

/// Root mean square of the error samples e with from ≤ t ≤ to (same units as e); nullopt when
/// no sample lies in the window.
std::optional<double> rms_error(const std::vector<double>& t, const std::vector<double>& e,
                                double from, double to);

}  // namespace nsq::core
