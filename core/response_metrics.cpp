#include "core/response_metrics.hpp"

#include <cmath>

namespace nsq::core {
namespace {

// First time at or after `start` at which the signal, flipped to rise positively, reaches
// `level`, interpolated between the samples around the crossing.
std::optional<double> first_crossing(const std::vector<double>& t, const std::vector<double>& y,
                                     double start, double sign, double level) {
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < start) continue;
    const double value = sign * y[i];
    if (value < level) continue;
    if (i == 0 || t[i - 1] < start) return t[i];
    const double previous = sign * y[i - 1];
    const double s = (level - previous) / (value - previous);
    return t[i - 1] + s * (t[i] - t[i - 1]);
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> rise_time(const std::vector<double>& t, const std::vector<double>& y,
                                double start, double amplitude,
                                const StepResponseOptions& options) {
  if (amplitude == 0.0) return std::nullopt;
  const double sign = amplitude > 0 ? 1.0 : -1.0;
  const double size = std::abs(amplitude);
  const std::optional<double> low = first_crossing(t, y, start, sign, options.rise_low * size);
  const std::optional<double> high = first_crossing(t, y, start, sign, options.rise_high * size);
  if (!low || !high) return std::nullopt;
  return *high - *low;
}

std::optional<double> settling_time(const std::vector<double>& t, const std::vector<double>& y,
                                    double start, double amplitude,
                                    const StepResponseOptions& options) {
  if (amplitude == 0.0 || t.empty()) return std::nullopt;
  const double band = options.settle_band * std::abs(amplitude);
  const auto excess = [&](size_t i) { return std::abs(y[i] - amplitude) - band; };
  if (excess(t.size() - 1) > 0) return std::nullopt;
  // Walk back from the end to the last sample outside the band.
  for (size_t i = t.size() - 1; i-- > 0;) {
    if (t[i] < start) break;
    if (excess(i) > 0) {
      const double s = excess(i) / (excess(i) - excess(i + 1));
      return t[i] + s * (t[i + 1] - t[i]) - start;
    }
  }
  return 0.0;
}

std::optional<double> rms_error(const std::vector<double>& t, const std::vector<double>& e,
                                double from, double to) {
  double sum = 0.0;
  size_t count = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < from || t[i] > to) continue;
    sum += e[i] * e[i];
    ++count;
  }
  if (count == 0) return std::nullopt;
  return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace nsq::core
