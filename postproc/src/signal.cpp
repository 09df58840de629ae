// Small signal helpers: interpolation and windowed trapezoidal integration.
#include "signal.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace dynstab::postproc::detail {

double interpolate(std::span<const double> t, std::span<const double> f, double x) {
  auto it = std::upper_bound(t.begin(), t.end(), x);
  std::size_t i = static_cast<std::size_t>(it - t.begin());
  if (i == 0) return f.front();
  if (i >= t.size()) return f.back();
  const double s = (x - t[i - 1]) / (t[i] - t[i - 1]);
  return f[i - 1] + s * (f[i] - f[i - 1]);
}

double integrate(std::span<const double> t, std::span<const double> f, double a, double b,
                 const std::function<double(double)>& w) {
  // Samples strictly inside (a, b), then the two interpolated ends.
  auto lo = std::upper_bound(t.begin(), t.end(), a);
  auto hi = std::lower_bound(t.begin(), t.end(), b);
  double t_prev = a;
  double g_prev = interpolate(t, f, a) * w(a);
  double sum = 0.0;
  for (auto it = lo; it < hi; ++it) {
    const std::size_t i = static_cast<std::size_t>(it - t.begin());
    const double g = f[i] * w(t[i]);
    sum += 0.5 * (g + g_prev) * (t[i] - t_prev);
    t_prev = t[i];
    g_prev = g;
  }
  const double g_end = interpolate(t, f, b) * w(b);
  sum += 0.5 * (g_end + g_prev) * (b - t_prev);
  return sum;
}

std::pair<std::size_t, std::size_t> sample_range(std::span<const double> t, double a, double b) {
  const double tol = 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
  auto lo = std::lower_bound(t.begin(), t.end(), a - tol);
  auto hi = std::upper_bound(t.begin(), t.end(), b + tol);
  return {static_cast<std::size_t>(lo - t.begin()), static_cast<std::size_t>(hi - t.begin())};
}

std::vector<std::string> split_csv(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<std::string> out;
  std::string field;
  bool quoted = false, was_quoted = false;
  auto finish = [&] {
    if (!was_quoted) {
      const auto b = field.find_first_not_of(" \t");
      const auto e = field.find_last_not_of(" \t");
      field = b == std::string::npos ? std::string() : field.substr(b, e - b + 1);
    }
    out.push_back(field);
    field.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
      was_quoted = true;
    } else if (ch == ',') {
      finish();
    } else {
      field += ch;
    }
  }
  if (quoted) throw std::invalid_argument("unclosed quote");
  finish();
  return out;
}

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
  return out;
}

std::string where(const std::string& source) { return source.empty() ? "" : source + ": "; }

std::string format_number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double leading_number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? std::numeric_limits<double>::quiet_NaN() : v;
}

}  // namespace dynstab::postproc::detail
