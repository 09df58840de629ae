#include "dynstab/solver/residual_history.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"

namespace dynstab::solver {
namespace {

constexpr const char* header = "iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change";
constexpr int n_columns = 8;

void put(std::string& line, const std::optional<double>& v) {
  line += ',';
  if (!v || !std::isfinite(*v)) return;  // unknown: empty, never 0 (nor inf/nan text)
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, *v, std::chars_format::general, 10);
  line.append(b, r.ptr);
}

}  // namespace

void ResidualHistory::truncate_after(long iteration) {
  while (!rows.empty() && rows.back().iteration > iteration) rows.pop_back();
}

void ResidualHistory::write_csv(const std::filesystem::path& path) const {
  std::string text = std::string(header) + "\n";
  for (const ResidualRow& r : rows) {
    std::string line = std::to_string(r.iteration);
    for (const auto& v : r.residual) put(line, v);
    put(line, r.cfl);
    put(line, r.load_change);
    text += line + "\n";
  }
  write_file_atomic(path, text);
}

ResidualHistory ResidualHistory::read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw IoError(path.string() + ": header is not \"" + std::string(header) + "\"");
  ResidualHistory h;
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    std::vector<std::string_view> f;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == ',') {
        f.emplace_back(line.data() + start, i - start);
        start = i + 1;
      }
    if (f.size() != n_columns)
      throw IoError(path.string() + ": row " + std::to_string(row) + " has " + std::to_string(f.size()) +
                    " fields, not " + std::to_string(n_columns));
    const auto number = [&](std::string_view s, int column) -> std::optional<double> {
      if (s.empty()) return std::nullopt;
      double v = 0.0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
        throw IoError(path.string() + ": row " + std::to_string(row) + ", column " + std::to_string(column + 1) +
                      ": '" + std::string(s) + "' is not a finite number");
      return v;
    };
    ResidualRow r;
    const auto it = number(f[0], 0);
    if (!it) throw IoError(path.string() + ": row " + std::to_string(row) + " has no iteration");
    r.iteration = static_cast<long>(*it);
    for (int k = 0; k < 5; ++k) r.residual[static_cast<std::size_t>(k)] = number(f[static_cast<std::size_t>(k + 1)], k + 1);
    r.cfl = number(f[6], 6);
    r.load_change = number(f[7], 7);
    h.rows.push_back(r);
  }
  return h;
}

}  // namespace dynstab::solver
