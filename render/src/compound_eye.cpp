#include "beeview/render/compound_eye.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "beeview/input_error.h"

namespace beeview::render {

CompoundEye::CompoundEye(const std::vector<eye::Direction>& right, double acceptance_deg) {
  if (right.empty()) throw InputError("", 0, "ommatidia", "the eye has no ommatidia");
  if (!std::isfinite(acceptance_deg) || !(acceptance_deg > 0) || !(acceptance_deg < 180))
    throw InputError("", 0, "acceptance_deg", "must be in (0, 180) degrees");
  for (const auto& d : right)
    if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg) || std::fabs(d.elevation_deg) > 90)
      throw InputError("", 0, "ommatidia", "non-finite or out-of-range direction");

  // Rows: sort by elevation, a new row where the elevation changes by > 1e-9.
  std::vector<std::size_t> order(right.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return right[a].elevation_deg < right[b].elevation_deg; });
  std::vector<int> row_of(right.size());
  std::vector<double> row_e;
  for (std::size_t i : order) {
    if (row_e.empty() || right[i].elevation_deg - row_e.back() > 1e-9) row_e.push_back(right[i].elevation_deg);
    row_of[i] = static_cast<int>(row_e.size()) - 1;
  }
  // Row 0 is the one nearest the equator (ties: the upper one).
  std::size_t zero = 0;
  for (std::size_t r = 1; r < row_e.size(); ++r)
    if (std::fabs(row_e[r]) < std::fabs(row_e[zero]) ||
        (std::fabs(row_e[r]) == std::fabs(row_e[zero]) && row_e[r] > row_e[zero]))
      zero = r;

  // Columns: within a row, a >= 0 ascending from 0, a < 0 descending from -1.
  std::vector<std::vector<std::size_t>> rows(row_e.size());
  for (std::size_t i = 0; i < right.size(); ++i) rows[row_of[i]].push_back(i);
  std::vector<int> column(right.size());
  for (auto& members : rows) {
    std::vector<std::size_t> pos, neg;
    for (std::size_t i : members) (right[i].azimuth_deg >= 0 ? pos : neg).push_back(i);
    std::sort(pos.begin(), pos.end(), [&](auto a, auto b) { return right[a].azimuth_deg < right[b].azimuth_deg; });
    std::sort(neg.begin(), neg.end(), [&](auto a, auto b) { return right[a].azimuth_deg > right[b].azimuth_deg; });
    for (std::size_t k = 0; k < pos.size(); ++k) column[pos[k]] = static_cast<int>(k);
    for (std::size_t k = 0; k < neg.size(); ++k) column[neg[k]] = -1 - static_cast<int>(k);
  }

  x_min_ = y_min_ = 1 << 30;
  x_max_ = y_max_ = -(1 << 30);
  for (std::size_t i = 0; i < right.size(); ++i) {
    const int row = row_of[i] - static_cast<int>(zero);
    EyeOmmatidium o{right[i].azimuth_deg, right[i].elevation_deg, acceptance_deg, row, column[i]};
    eyes_[1].push_back(o);
    o.azimuth_deg = -o.azimuth_deg;  // the left eye is the mirror image
    o.column = -o.column;
    eyes_[0].push_back(o);
    x_min_ = std::min(x_min_, column[i]);
    x_max_ = std::max(x_max_, column[i]);
    y_min_ = std::min(y_min_, row);
    y_max_ = std::max(y_max_, row);
  }
}

void CompoundEye::set_offset_m(int eye, const Eigen::Vector3d& offset) {
  if (!offset.allFinite()) throw InputError("", 0, "eye_offset", "must be three finite numbers");
  offsets_[eye] = offset;
}

int CompoundEye::image_width(int s) const { return 2 * ((x_max_ - x_min_ + 1) * s + s / 2) + 2 * s; }
int CompoundEye::image_height(int s) const { return (y_max_ - y_min_ + 1) * s; }

void CompoundEye::pixel(int eye, std::size_t index, int s, int& x0, int& y0) const {
  const EyeOmmatidium& o = eyes_[eye][index];
  const bool odd = (o.row % 2) != 0;
  y0 = (y_max_ - o.row) * s;
  if (eye == 1) {
    // Right eye: lateral (larger column) to the right; odd rows shift right.
    x0 = image_width(s) / 2 + s + (o.column - x_min_) * s + (odd ? s / 2 : 0);
  } else {
    // Left eye: mirrored, lateral to the left; odd rows shift left, i.e. even rows right.
    x0 = (o.column + x_max_) * s + (odd ? 0 : s / 2);
  }
}

Image CompoundEye::paint(const std::vector<Rgb>& colours, int s) const {
  if (s < 1) throw InputError("", 0, "ommatidium_px", "must be at least 1 pixel");
  if (colours.size() != size()) throw InputError("", 0, "colours", "one colour per ommatidium expected");
  Image img(image_width(s), image_height(s));
  std::size_t k = 0;
  for (int eye = 0; eye < 2; ++eye)
    for (std::size_t i = 0; i < eyes_[eye].size(); ++i, ++k) {
      int x0, y0;
      pixel(eye, i, s, x0, y0);
      for (int y = y0; y < y0 + s; ++y)
        for (int x = x0; x < x0 + s; ++x) {
          img.at(x, y, 0) = colours[k].r;
          img.at(x, y, 1) = colours[k].g;
          img.at(x, y, 2) = colours[k].b;
        }
    }
  return img;
}

std::string agent_csv(const CompoundEye& eye, const std::vector<Rgb>& colours) {
  if (colours.size() != eye.size()) throw InputError("", 0, "colours", "one colour per ommatidium expected");
  std::string out = "eye,index,azimuth_deg,elevation_deg,r,g,b\n";
  char buf[256];
  std::size_t k = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k) {
      const auto& o = eye.ommatidia(e)[i];
      std::snprintf(buf, sizeof buf, "%d,%zu,%.17g,%.17g,%.9g,%.9g,%.9g\n", e, i, o.azimuth_deg, o.elevation_deg,
                    colours[k].r, colours[k].g, colours[k].b);
      out += buf;
    }
  return out;
}

std::string agent_npy(const CompoundEye& eye, const std::vector<Rgb>& colours) {
  if (colours.size() != eye.size()) throw InputError("", 0, "colours", "one colour per ommatidium expected");
  // NPY format 1.0: magic, version, little-endian header length, a Python
  // dict literal padded with spaces to a multiple of 64 bytes, then the data.
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(eye.size()) + ", 7), }";
  const std::size_t prefix = 10;
  std::size_t total = prefix + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const std::uint16_t len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xFF);
  out += static_cast<char>(len >> 8);
  out += header;
  std::size_t k = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k) {
      const auto& o = eye.ommatidia(e)[i];
      const double row[7] = {static_cast<double>(e), static_cast<double>(i), o.azimuth_deg, o.elevation_deg,
                             colours[k].r, colours[k].g, colours[k].b};
      out.append(reinterpret_cast<const char*>(row), sizeof row);  // x86-64: little-endian
    }
  return out;
}

}  // namespace beeview::render
