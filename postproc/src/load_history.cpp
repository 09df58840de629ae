// Load histories (forces.csv, read and written by dynstab/load_history.hpp): component sums.
#include <algorithm>
#include <cmath>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {

std::vector<ComponentGroup> default_components(const std::vector<std::string>& families) {
  ComponentGroup fins{"fins", {}}, nose_body{"nose_body", {}}, base{"base", {}};
  std::vector<ComponentGroup> others;
  for (const auto& f : families) {
    if (f.rfind("fin", 0) == 0) {
      fins.families.push_back(f);
    } else if (f == "nose" || f == "body") {
      nose_body.families.push_back(f);
    } else if (f == "base") {
      base.families.push_back(f);
    } else {
      others.push_back({f, {f}});
    }
  }
  std::vector<ComponentGroup> out;
  for (auto* g : {&fins, &nose_body, &base}) {
    if (!g->families.empty()) out.push_back(*g);
  }
  out.insert(out.end(), others.begin(), others.end());
  return out;
}

LoadHistory with_components(const LoadHistory& history, const std::vector<ComponentGroup>& groups) {
  LoadHistory out = history;
  const auto families = history.families();
  for (const auto& g : groups) {
    for (const auto& f : g.families) {
      if (std::find(families.begin(), families.end(), f) == families.end()) {
        throw InputError(detail::where(history.source) + "component '" + g.name +
                         "': no wall family '" + f + "' in the load history");
      }
    }
    // A group of one family named as the family ("base") is that family's columns.
    if (g.families.size() == 1 && g.families.front() == g.name) continue;
    if (std::find(families.begin(), families.end(), g.name) != families.end()) {
      throw InputError(detail::where(history.source) + "component '" + g.name +
                       "' has the name of a wall family but other members");
    }
    for (auto c : loads::coefficient_names) {
      std::vector<double> sum(history.n_rows(), 0.0);
      for (const auto& f : g.families) {
        const auto& col = history.column(loads::patch_column(f, c));
        for (std::size_t r = 0; r < sum.size(); ++r) sum[r] += col[r];
      }
      out.add_column(loads::patch_column(g.name, c), std::move(sum));
    }
    out.components.push_back(g.name);
  }
  return out;
}

double patch_sum_mismatch(const LoadHistory& history) {
  const auto families = history.families();
  if (families.empty()) return 0.0;
  double worst = 0.0;
  for (auto c : loads::coefficient_names) {
    const auto& total = history.column(c);
    std::vector<double> sum(history.n_rows(), 0.0);
    for (const auto& f : families) {
      const auto& col = history.column(loads::patch_column(f, c));
      for (std::size_t r = 0; r < sum.size(); ++r) sum[r] += col[r];
    }
    for (std::size_t r = 0; r < sum.size(); ++r) worst = std::max(worst, std::abs(sum[r] - total[r]));
  }
  return worst;
}

}  // namespace dynstab::postproc
