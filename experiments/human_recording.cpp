#include "experiments/human_recording.h"

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "experiments/config.h"

namespace handsim {

std::vector<HumanRecordingFrame> loadHumanRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the recording");
  const std::vector<std::string> want = humanFrameColumns();
  std::vector<int> col(want.size() + 1, -1);  // time_s, then the frame columns
  std::vector<HumanRecordingFrame> out;
  std::string line;
  int lineno = 0;
  bool header = false;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!header) {
      header = true;
      for (size_t k = 0; k < f.size(); ++k) {
        if (f[k] == "time_s") col[0] = static_cast<int>(k);
        for (size_t w = 0; w < want.size(); ++w)
          if (f[k] == want[w]) col[w + 1] = static_cast<int>(k);
      }
      if (col[0] < 0) throw ConfigError(where + "time_s: missing column");
      for (size_t w = 0; w < want.size(); ++w)
        if (col[w + 1] < 0) throw ConfigError(where + want[w] + ": missing column");
      continue;
    }
    auto value = [&](size_t w) {
      const std::string& name = w == 0 ? std::string("time_s") : want[w - 1];
      const int k = col[w];
      if (k >= static_cast<int>(f.size())) throw ConfigError(where + name + ": missing value");
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(f[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != f[k].size() || !std::isfinite(v))
        throw ConfigError(where + name + ": expected a finite number, got '" + f[k] + "'");
      return v;
    };
    HumanRecordingFrame fr;
    fr.time_s = value(0);
    if (!out.empty() && !(fr.time_s > out.back().time_s)) throw ConfigError(where + "time_s: must increase strictly");
    std::array<double, 4 * kHumanFingerCount> deg{};
    for (size_t w = 0; w < want.size(); ++w) deg[w] = value(w + 1);
    fr.frame = humanFrameFromDegrees(deg);
    out.push_back(fr);
  }
  if (out.size() < 2) throw ConfigError(path + ": recording: expected at least 2 frames");
  return out;
}

}  // namespace handsim
