// surface.stl: ASCII STL with one solid per component (format described at stl_file).
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "dynstab/atomic_file.hpp"
#include "dynstab/geometry.hpp"

namespace dynstab::geometry {

std::vector<std::string> component_names(int fin_count) {
  std::vector<std::string> names{"nose", "body", "base"};
  for (int k = 1; k <= fin_count; ++k) names.push_back("fin" + std::to_string(k));
  return names;
}

std::string format_stl(const TriangleSurface& surface) {
  std::string out;
  out.reserve(surface.triangles.size() * 260);
  char buf[200];
  auto vertex = [&](const std::array<double, 3>& p) {
    // 17 significant digits: the value read back is bit-identical, so vertices that are
    // shared between facets (and between solids) weld exactly.
    std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    out += buf;
  };
  for (std::size_t c = 0; c < surface.component_names.size(); ++c) {
    out += "solid " + surface.component_names[c] + "\n";
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
      if (surface.component[t] != c) continue;
      const auto& a = surface.points[surface.triangles[t][0]];
      const auto& b = surface.points[surface.triangles[t][1]];
      const auto& d = surface.points[surface.triangles[t][2]];
      const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const std::array<double, 3> v{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
      std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& x : n) x = len > 0 ? x / len : 0.0;
      std::snprintf(buf, sizeof buf, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n[0], n[1], n[2]);
      out += buf;
      vertex(a);
      vertex(b);
      vertex(d);
      out += "    endloop\n  endfacet\n";
    }
    out += "endsolid " + surface.component_names[c] + "\n";
  }
  return out;
}

namespace {

// Whitespace-separated tokens with line numbers for errors.
struct Tokens {
  std::string_view text;
  std::size_t pos = 0;
  int line = 1;

  std::string_view next() {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) {
      if (text[pos] == '\n') ++line;
      ++pos;
    }
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    return text.substr(start, pos - start);
  }
  std::string rest_of_line() {
    const std::size_t start = pos;
    while (pos < text.size() && text[pos] != '\n') ++pos;
    std::string s(text.substr(start, pos - start));
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(s.begin());
    return s;
  }
};

}  // namespace

TriangleSurface parse_stl(std::string_view text, const std::string& where) {
  TriangleSurface s;
  Tokens tk{text};
  std::map<std::array<double, 3>, std::size_t> index;  // weld by exact position
  auto bad = [&](const std::string& what) -> IoError {
    return IoError(where + ":" + std::to_string(tk.line) + ": not an ASCII STL: " + what);
  };
  auto expect = [&](std::string_view word) {
    const std::string_view w = tk.next();
    if (w != word) throw bad("expected '" + std::string(word) + "', got '" + std::string(w) + "'");
  };
  auto number = [&]() {
    const std::string_view w = tk.next();
    double v = 0;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size()) throw bad("expected a number, got '" + std::string(w) + "'");
    return v;
  };
  for (std::string_view w = tk.next(); !w.empty(); w = tk.next()) {
    if (w != "solid") throw bad("expected 'solid', got '" + std::string(w) + "'");
    const std::size_t comp = s.component_names.size();
    s.component_names.push_back(tk.rest_of_line());
    for (std::string_view f = tk.next();; f = tk.next()) {
      if (f == "endsolid") {
        tk.rest_of_line();
        break;
      }
      if (f != "facet") throw bad("expected 'facet' or 'endsolid', got '" + std::string(f) + "'");
      expect("normal");
      number();
      number();
      number();
      expect("outer");
      expect("loop");
      std::array<std::size_t, 3> tri{};
      for (auto& v : tri) {
        expect("vertex");
        const std::array<double, 3> p{number(), number(), number()};
        const auto [it, fresh] = index.try_emplace(p, s.points.size());
        if (fresh) s.points.push_back(p);
        v = it->second;
      }
      expect("endloop");
      expect("endfacet");
      s.triangles.push_back(tri);
      s.component.push_back(comp);
    }
  }
  if (s.triangles.empty()) throw bad("no facets");
  return s;
}

TriangleSurface read_stl(const std::filesystem::path& path) { return parse_stl(read_file(path), path.string()); }

}  // namespace dynstab::geometry
