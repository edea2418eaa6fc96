#include "beeview/render/accuracy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace beeview::render {

std::vector<double> ommatidium_errors_255(const std::vector<Rgb>& view, const std::vector<Rgb>& reference) {
  if (view.size() != reference.size())
    throw std::invalid_argument("view_error: the view and the reference have different ommatidium counts");
  if (view.empty()) throw std::invalid_argument("view_error: empty view");
  std::vector<double> e(view.size());
  for (std::size_t i = 0; i < view.size(); ++i) {
    const double dr = (static_cast<double>(view[i].r) - reference[i].r) * 255.0;
    const double dg = (static_cast<double>(view[i].g) - reference[i].g) * 255.0;
    const double db = (static_cast<double>(view[i].b) - reference[i].b) * 255.0;
    e[i] = std::sqrt((dr * dr + dg * dg + db * db) / 3.0);
  }
  return e;
}

ViewError view_error(const std::vector<Rgb>& view, const std::vector<Rgb>& reference) {
  std::vector<double> e = ommatidium_errors_255(view, reference);
  ViewError out;
  double ss = 0;
  for (double x : e) ss += x * x;
  out.rmse_255 = std::sqrt(ss / static_cast<double>(e.size()));
  // Nearest-rank percentile: the smallest value with at least 99 % of the errors at or below it.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(e.size())));
  std::nth_element(e.begin(), e.begin() + (rank - 1), e.end());
  out.p99_255 = e[rank - 1];
  out.max_255 = *std::max_element(e.begin() + (rank - 1), e.end());
  if (std::any_of(e.begin(), e.end(), [](double x) { return std::isnan(x); }))
    out.rmse_255 = out.p99_255 = out.max_255 = std::nan("");
  return out;
}

}  // namespace beeview::render
