// Cut sheets: every panel's flat outline, offset inward by half the joint, packed in rows on
// sheets (docs/fabrication.md "Cut sheets").
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "fabricate/fabricate.h"

namespace dupin {
namespace {

Vec2 inward_normal(const Vec2& from, const Vec2& to) {
  const Vec2 d = (to - from).normalized();
  return {-d.y(), d.x()};  // left of the side: inside a counter-clockwise polygon
}

// Consecutive corners that (nearly) coincide would leave a side without a direction; a
// planarized boundary cell can have a side of 1e-8 of its size.
std::vector<Vec2> drop_repeated(const std::vector<Vec2>& q) {
  double size = 0;
  for (const auto& a : q)
    for (const auto& b : q) size = std::max(size, (a - b).norm());
  std::vector<Vec2> out;
  for (size_t i = 0; i < q.size(); ++i)
    if ((q[i] - q[(i + 1) % q.size()]).norm() > 1e-6 * size) out.push_back(q[i]);
  return out;
}

double median(std::vector<double> x) {
  if (x.empty()) return 0;
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

struct Part {
  int panel = 0;
  std::vector<Vec2> outline;  // the cut line, in the panel's frame
  Vec2 lo, hi;                // its bounding box
};

std::vector<Part> cut_parts(const std::vector<Panel>& panels, double inset) {
  std::vector<Part> parts;
  for (const auto& p : panels) {
    if (p.outline.size() < 3) continue;
    Part part{p.id, inset > 0 ? offset_outline(p.outline, inset) : p.outline, {}, {}};
    if (part.outline.empty())
      throw InvalidInput("fabricate: joint_width " + format_number(2 * inset) + " leaves nothing of panel " +
                             std::to_string(p.id) + " (diameter " + format_number(p.diameter) + ")",
                         "params.joint_width");
    part.lo = part.hi = part.outline[0];
    for (const auto& q : part.outline) {
      part.lo = part.lo.cwiseMin(q);
      part.hi = part.hi.cwiseMax(q);
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace

namespace {

// The mitred offset of a polygon, or the index of a side the offset turned around (-1 if none),
// or -2 when it cannot be offset at all (a hairpin corner, or it turned inside out).
int mitre_offset(const std::vector<Vec2>& q, double distance, std::vector<Vec2>& out) {
  const size_t n = q.size();
  out.assign(n, Vec2::Zero());
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = inward_normal(q[(i + n - 1) % n], q[i]), b = inward_normal(q[i], q[(i + 1) % n]);
    const double c = 1.0 + a.dot(b);
    if (c < 1e-9) return -2;  // a hairpin corner: its mitre runs off to infinity
    out[i] = q[i] + distance * (a + b) / c;
  }
  // Every side keeps its direction and the polygon its orientation, or the offset went through it.
  double area = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 d0 = q[(i + 1) % n] - q[i], d1 = out[(i + 1) % n] - out[i];
    if (d0.dot(d1) <= 0) return int(i);
    area += out[i].x() * out[(i + 1) % n].y() - out[i].y() * out[(i + 1) % n].x();
  }
  return area > 0 ? -1 : -2;
}

}  // namespace

std::vector<Vec2> offset_outline(const std::vector<Vec2>& outline, double distance) {
  std::vector<Vec2> q = drop_repeated(outline), out;
  // A side shorter than the offset eats it (its neighbours' offsets meet before it): drop its
  // end corner and offset again, as many times as there are such sides.
  while (q.size() >= 3) {
    const int turned = mitre_offset(q, distance, out);
    if (turned == -1) return out;
    if (turned == -2) return {};
    q.erase(q.begin() + (turned + 1) % int(q.size()));
  }
  return {};
}

SheetLayout layout_sheets(const std::vector<Panel>& panels, const FabricateOptions& opt,
                          std::vector<std::string>* warnings) {
  std::vector<Part> parts = cut_parts(panels, 0.5 * opt.joint_width);
  std::vector<double> diameters;
  for (const auto& p : panels) diameters.push_back(p.diameter);
  const double size = median(diameters);
  SheetLayout out;
  out.spacing = opt.sheet_spacing > 0 ? opt.sheet_spacing : 0.05 * size;
  out.text_height = 0.15 * size;
  double widest = 0;
  for (const auto& p : parts) widest = std::max({widest, p.hi.x() - p.lo.x(), p.hi.y() - p.lo.y()});
  out.width = opt.sheet_width > 0 ? opt.sheet_width : std::max(10 * size, widest + 2 * out.spacing);
  out.height = opt.sheet_height > 0 ? opt.sheet_height : out.width;
  if (parts.empty()) return out;

  // Tallest first, then by id: each row's first part sets its height.
  std::vector<size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  auto height = [&](size_t i) { return parts[i].hi.y() - parts[i].lo.y(); };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return height(a) > height(b); });
  const double s = out.spacing;
  double x = s, y = s, row = 0;
  int sheet = 0;
  std::vector<size_t> oversized;
  for (size_t i : order) {
    const Part& p = parts[i];
    const double w = p.hi.x() - p.lo.x(), h = height(i);
    if (w + 2 * s > out.width || h + 2 * s > out.height) {
      oversized.push_back(i);
      continue;
    }
    if (x + w + s > out.width) {  // next row
      x = s;
      y += row + s;
      row = 0;
    }
    if (y + h + s > out.height) {  // next sheet
      ++sheet;
      x = y = s;
      row = 0;
    }
    const Vec2 t(x - p.lo.x(), y - p.lo.y());
    SheetPart sp{p.panel, sheet, p.outline, t};
    for (auto& q : sp.outline) q += t;
    out.parts.push_back(std::move(sp));
    x += w + s;
    row = std::max(row, h);
  }
  out.num_sheets = out.parts.empty() ? 0 : sheet + 1;
  for (size_t i : oversized) {
    const Part& p = parts[i];
    const Vec2 t(s - p.lo.x(), s - p.lo.y());
    SheetPart sp{p.panel, out.num_sheets++, p.outline, t};
    for (auto& q : sp.outline) q += t;
    out.parts.push_back(std::move(sp));
    if (warnings) {
      std::ostringstream w;
      w << "fabricate: panel " << p.panel << " (" << p.hi.x() - p.lo.x() << " x " << p.hi.y() - p.lo.y()
        << ") does not fit a " << out.width << " x " << out.height << " sheet with spacing " << s
        << ": it has a sheet of its own";
      warnings->push_back(w.str());
    }
  }
  return out;
}

}  // namespace dupin
