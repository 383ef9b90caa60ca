#include "history.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace rfa::app {
namespace {

std::ofstream openFile(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

void finish(std::ofstream& out, const std::string& path) {
  if (!out.flush()) throw std::runtime_error("writing " + path + " failed");
}

// A "nice" axis maximum: 1, 2 or 5 times a power of ten, at least `value`.
double niceCeiling(double value) {
  if (!(value > 0.0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (const double step : {1.0, 2.0, 5.0, 10.0})
    if (step * decade >= value) return step * decade;
  return 10.0 * decade;
}

// One panel: a polyline of value(point) over time, with its axes and 5 ticks.
void panel(std::ofstream& out, const std::vector<HistoryPoint>& history, double top,
           const char* title, const char* colour, double low,
           const std::function<double(const HistoryPoint&)>& value) {
  const double left = 70.0, width = 560.0, height = 180.0;
  const double tEnd = niceCeiling(history.empty() ? 1.0 : history.back().timeS);
  double high = low + 1e-9;
  for (const HistoryPoint& p : history) high = std::max(high, value(p));
  high = low + niceCeiling(high - low);
  char text[256];
  std::snprintf(text, sizeof text,
                "<text x=\"%g\" y=\"%g\" font-size=\"14\">%s</text>\n"
                "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" "
                "stroke=\"#444\"/>\n",
                left, top - 8.0, title, left, top, width, height);
  out << text;
  for (int tick = 0; tick <= 5; ++tick) {
    const double y = top + height - tick * height / 5.0, x = left + tick * width / 5.0;
    std::snprintf(text, sizeof text,
                  "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"end\">%.4g</text>\n"
                  "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"middle\">%.4g</text>\n",
                  left - 6.0, y + 4.0, low + tick * (high - low) / 5.0, x, top + height + 15.0,
                  tick * tEnd / 5.0);
    out << text;
  }
  out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
  for (const HistoryPoint& p : history) {
    std::snprintf(text, sizeof text, "%.2f,%.2f ", left + width * p.timeS / tEnd,
                  top + height - height * (value(p) - low) / (high - low));
    out << text;
  }
  out << "\"/>\n";
}

}  // namespace

void writeHistoryCsv(const std::string& path, const std::vector<HistoryPoint>& history) {
  std::ofstream out = openFile(path);
  out << "time_s,lesion_volume_cm3,max_temperature_c\n";
  char line[96];
  for (const HistoryPoint& p : history) {
    std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g\n", p.timeS, p.lesionCm3, p.maxTemperatureC);
    out << line;
  }
  finish(out, path);
}

void writeHistorySvg(const std::string& path, const std::vector<HistoryPoint>& history) {
  std::ofstream out = openFile(path);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"660\" height=\"500\" "
         "font-family=\"sans-serif\">\n<rect width=\"660\" height=\"500\" fill=\"white\"/>\n";
  panel(out, history, 30.0, "Lesion volume (cm^3, P(death) > 0.63)", "#c0392b", 0.0,
        [](const HistoryPoint& p) { return p.lesionCm3; });
  panel(out, history, 270.0, "Maximum temperature (C)", "#2471a3", 37.0,
        [](const HistoryPoint& p) { return p.maxTemperatureC; });
  out << "<text x=\"350\" y=\"490\" font-size=\"12\" text-anchor=\"middle\">time (s)</text>\n"
         "</svg>\n";
  finish(out, path);
}

}  // namespace rfa::app
