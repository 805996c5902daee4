#include "wavecue/cueing/csv.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

namespace wavecue::cueing {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const auto pos = line.find(',', start);
    out.push_back(trim(line.substr(start, pos == std::string_view::npos ? pos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return out;
}

}  // namespace

CueCsv read_cue_csv(std::istream& in, const std::string& name) {
  static const char* kCols[7] = {"t_s", "fx", "fy", "fz", "wx", "wy", "wz"};
  std::string line;
  std::size_t line_no = 0;
  if (!std::getline(in, line)) throw std::runtime_error(name + ": empty file, expected a header row");
  ++line_no;
  const auto header = split(line);
  std::size_t idx[7];
  for (std::size_t c = 0; c < 7; ++c) {
    idx[c] = header.size();
    for (std::size_t h = 0; h < header.size(); ++h) {
      if (header[h] == kCols[c]) {
        if (idx[c] != header.size())
          throw std::runtime_error(name + ": line 1: column " + kCols[c] + " appears twice");
        idx[c] = h;
      }
    }
    if (idx[c] == header.size())
      throw std::runtime_error(name + ": line 1: missing column " + kCols[c] +
                               " (need t_s, fx, fy, fz, wx, wy, wz)");
  }

  CueCsv out;
  double t_prev = 0, dt0 = 0;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    ++row;
    const std::string where = name + ": row " + std::to_string(row) + " (line " +
                              std::to_string(line_no) + ")";
    const auto f = split(line);
    if (f.size() != header.size())
      throw std::runtime_error(where + ": " + std::to_string(f.size()) + " fields, header has " +
                               std::to_string(header.size()));
    double v[7];
    for (std::size_t c = 0; c < 7; ++c) {
      const auto s = f[idx[c]];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v[c]);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw std::runtime_error(where + ", column " + kCols[c] + ": '" + std::string(s) +
                                 "' is not a number");
      if (!std::isfinite(v[c]))
        throw std::runtime_error(where + ", column " + kCols[c] + ": '" + std::string(s) +
                                 "' is not finite (NaN/inf are refused)");
    }
    if (row > 1) {
      const double dt = v[0] - t_prev;
      if (!(dt > 0))
        throw std::runtime_error(where + ", column t_s: time " + std::string(f[idx[0]]) +
                                 " is not after the previous row's");
      if (row == 2) {
        dt0 = dt;
      } else if (std::fabs(dt - dt0) > 0.01 * dt0) {
        throw std::runtime_error(where + ", column t_s: step " + std::to_string(dt) +
                                 " s differs from the first step " + std::to_string(dt0) +
                                 " s by more than 1 % (the washout needs a fixed step)");
      }
    }
    t_prev = v[0];
    MotionCue c;
    c.t = static_cast<time_ns>(std::llround(v[0] * 1e9));
    c.f_H_H = {v[1], v[2], v[3]};
    c.w_WH_H = {v[4], v[5], v[6]};
    out.cues.push_back(c);
  }
  if (out.cues.size() < 2)
    throw std::runtime_error(name + ": need at least two data rows (found " +
                             std::to_string(out.cues.size()) + ")");
  out.sample_period_s = dt0;
  return out;
}

}  // namespace wavecue::cueing
