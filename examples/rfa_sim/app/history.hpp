// The treatment's course: the lesion volume and the maximum temperature at
// each rendered step, written as CSV and as an SVG plot (two panels).
#pragma once

#include <string>
#include <vector>

namespace rfa::app {

struct HistoryPoint {
  double timeS = 0.0;
  double lesionCm3 = 0.0;
  double maxTemperatureC = 0.0;
};

/// Throws std::runtime_error when a file cannot be written.
void writeHistoryCsv(const std::string& path, const std::vector<HistoryPoint>& history);
void writeHistorySvg(const std::string& path, const std::vector<HistoryPoint>& history);

}  // namespace rfa::app
