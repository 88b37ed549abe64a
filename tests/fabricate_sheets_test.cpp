// Cut sheets: the layout keeps every part on its sheet without overlaps and moves outlines only
// by a translation; the joint offset shrinks a regular hexagon to the known size; the SVG is
// well-formed XML and the DXF reads back (both parsed here), each reproducing every outline and
// label to 1e-9.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/errors.h"
#include "fabricate/fabricate.h"
#include "fabricate_test_util.h"
#include "io/sheets.h"

using namespace dupin;

namespace {

// Hexagons and two rings of rectangles of different heights: parts of several sizes.
PolyMesh mixed_mesh() {
  PolyMesh m = test::hexagon_grid(0.5, 2, Eigen::Matrix3d::Identity(), Vec3::Zero());
  const PolyMesh c = test::cylinder_rings(3.0, 10, {0.0, 0.8, 2.0});
  const int off = m.num_vertices();
  m.V.insert(m.V.end(), c.V.begin(), c.V.end());
  for (auto f : c.F) {
    for (int& v : f) v += off;
    m.F.push_back(f);
  }
  return m;
}

struct Box {
  Vec2 lo, hi;
};
Box box_of(const std::vector<Vec2>& q) {
  Box b{q[0], q[0]};
  for (const auto& p : q) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

void expect_layout_valid(const FabricationResult& r) {
  const SheetLayout& s = r.sheets;
  ASSERT_EQ(s.parts.size(), r.panels.size());
  for (size_t i = 0; i < s.parts.size(); ++i) {
    const SheetPart& a = s.parts[i];
    const Box b = box_of(a.outline);
    EXPECT_GE(b.lo.x(), s.spacing - 1e-12);
    EXPECT_GE(b.lo.y(), s.spacing - 1e-12);
    EXPECT_LE(b.hi.x(), s.width - s.spacing + 1e-12);
    EXPECT_LE(b.hi.y(), s.height - s.spacing + 1e-12);
    EXPECT_LT(a.sheet, s.num_sheets);
    for (size_t j = 0; j < i; ++j) {
      if (s.parts[j].sheet != a.sheet) continue;
      const Box c = box_of(s.parts[j].outline);
      const bool apart = b.lo.x() >= c.hi.x() + s.spacing - 1e-12 || c.lo.x() >= b.hi.x() + s.spacing - 1e-12 ||
                         b.lo.y() >= c.hi.y() + s.spacing - 1e-12 || c.lo.y() >= b.hi.y() + s.spacing - 1e-12;
      EXPECT_TRUE(apart) << "parts " << a.id << " and " << s.parts[j].id << " overlap";
    }
  }
}

TEST(FabricateLayout, PartsOnSheetsTranslatedOnly) {
  const PolyMesh m = mixed_mesh();
  const FabricationResult r = fabricate(m, {.sheet_width = 4.0, .sheet_height = 3.0, .sheet_spacing = 0.05});
  EXPECT_EQ(r.sheets.width, 4.0);
  EXPECT_EQ(r.sheets.height, 3.0);
  EXPECT_GT(r.sheets.num_sheets, 1);
  EXPECT_TRUE(r.warnings.empty());
  expect_layout_valid(r);
  for (const SheetPart& p : r.sheets.parts) {
    const Panel& panel = r.panels[p.id];
    ASSERT_EQ(p.outline.size(), panel.outline.size());
    for (size_t i = 0; i < p.outline.size(); ++i) EXPECT_NEAR((p.outline[i] - p.offset - panel.outline[i]).norm(), 0, 1e-12);
  }
}

TEST(FabricateLayout, AutomaticSheetHoldsEveryPart) {
  const FabricationResult r = fabricate(mixed_mesh());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.sheets.width, r.sheets.height);
  expect_layout_valid(r);
}

TEST(FabricateLayout, OversizedPartGetsItsOwnSheet) {
  const FabricationResult r = fabricate(mixed_mesh(), {.sheet_width = 1.2, .sheet_height = 1.2, .sheet_spacing = 0.01});
  ASSERT_FALSE(r.warnings.empty());  // the 3.0-radius cylinder's 1.2-high rectangles are 1.85 wide
  EXPECT_NE(r.warnings[0].find("does not fit"), std::string::npos);
  EXPECT_EQ(r.sheets.parts.size(), r.panels.size());
}

TEST(FabricateLayout, JointOffsetShrinksARegularHexagon) {
  const double side = 1.0, joint = 0.1;
  const PolyMesh m = test::hexagon_grid(side, 0, Eigen::Matrix3d::Identity(), Vec3::Zero());
  const FabricationResult r = fabricate(m, {.joint_width = joint});
  ASSERT_EQ(r.sheets.parts.size(), 1u);
  // apothem a → a − joint/2; a regular hexagon of apothem a has area 2√3 a²
  const double a = side * std::sqrt(3.0) / 2 - joint / 2;
  const auto& q = r.sheets.parts[0].outline;
  double area = 0;
  for (size_t i = 0; i < q.size(); ++i) area += 0.5 * (q[i].x() * q[(i + 1) % 6].y() - q[i].y() * q[(i + 1) % 6].x());
  EXPECT_NEAR(area, 2 * std::sqrt(3.0) * a * a, 1e-12);
  for (const auto& p : q) EXPECT_NEAR((p - r.sheets.parts[0].offset).norm(), a / std::cos(std::numbers::pi / 6), 1e-12);
  try {
    fabricate(m, {.joint_width = 2.0});
    FAIL() << "a joint wider than the panel";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "params.joint_width");
  }
}

TEST(FabricateLayout, JointOffsetSurvivesTinyAndVanishingSides) {
  // A unit square with a side of 1e-9 at one corner (as planarization leaves on some boundary
  // cells): the offset is the square's, inset by the distance.
  const std::vector<Vec2> tiny{{0, 0}, {1, 0}, {1, 1}, {1e-9, 1}, {0, 1 - 1e-9}};
  const auto a = offset_outline(tiny, 0.1);
  ASSERT_EQ(a.size(), 4u);
  for (const auto& p : a) EXPECT_NEAR(std::max(std::abs(p.x() - 0.5), std::abs(p.y() - 0.5)), 0.4, 1e-6);
  // A side shorter than the offset can keep (a chamfer of 0.02 between two 45° turns) vanishes:
  // its neighbours' offsets meet, and the result is a valid polygon inside the original.
  const std::vector<Vec2> chamfer{{0, 0}, {1, 0}, {1, 0.98}, {0.98, 1}, {0, 1}};
  const auto b = offset_outline(chamfer, 0.1);
  ASSERT_GE(b.size(), 4u);
  double area = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    area += 0.5 * (b[i].x() * b[(i + 1) % b.size()].y() - b[i].y() * b[(i + 1) % b.size()].x());
    EXPECT_GT(b[i].x(), 0.09);
    EXPECT_GT(b[i].y(), 0.09);
    EXPECT_LT(b[i].x() + b[i].y(), 1.98);
  }
  EXPECT_GT(area, 0.6);
  EXPECT_LT(area, 0.64);
}

// ---- SVG: a strict little XML reader (elements, quoted attributes, text), enough to reject a
// malformed document and read the drawing back.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attr;
  std::string text;
  std::vector<XmlElement> children;
};

class XmlReader {
 public:
  explicit XmlReader(const std::string& s) : s_(s) {}
  XmlElement document() {
    if (s_.compare(0, 5, "<?xml") == 0) i_ = s_.find("?>") + 2;
    skip_space();
    XmlElement root = element();
    skip_space();
    if (i_ != s_.size()) throw std::runtime_error("xml: text after the root element");
    return root;
  }

 private:
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void expect(char c) {
    if (i_ >= s_.size() || s_[i_] != c) throw std::runtime_error(std::string("xml: expected ") + c + " at " + std::to_string(i_));
    ++i_;
  }
  std::string name() {
    const size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' || s_[i_] == ':' || s_[i_] == '_')) ++i_;
    if (i_ == b) throw std::runtime_error("xml: expected a name at " + std::to_string(i_));
    return s_.substr(b, i_ - b);
  }
  XmlElement element() {
    expect('<');
    XmlElement e;
    e.name = name();
    for (;;) {
      skip_space();
      if (i_ < s_.size() && s_[i_] == '/') {
        ++i_;
        expect('>');
        return e;
      }
      if (i_ < s_.size() && s_[i_] == '>') break;
      const std::string key = name();
      expect('=');
      expect('"');
      const size_t end = s_.find('"', i_);
      const std::string value = s_.substr(i_, end - i_);
      if (value.find_first_of("<&") != std::string::npos) throw std::runtime_error("xml: unescaped attribute");
      if (!e.attr.emplace(key, value).second) throw std::runtime_error("xml: repeated attribute " + key);
      i_ = end + 1;
    }
    ++i_;
    for (;;) {
      const size_t lt = s_.find('<', i_);
      e.text += s_.substr(i_, lt - i_);
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e.name) throw std::runtime_error("xml: </" + e.name + "> expected");
        expect('>');
        if (e.text.find('&') != std::string::npos) throw std::runtime_error("xml: entity in text");
        return e;
      }
      e.children.push_back(element());
    }
  }
  const std::string& s_;
  size_t i_ = 0;
};

std::vector<double> numbers(const std::string& s) {
  std::vector<double> out;
  static const std::regex num("[-+]?[0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?");
  for (std::sregex_iterator it(s.begin(), s.end(), num), end; it != end; ++it) out.push_back(std::stod(it->str()));
  return out;
}

TEST(FabricateSheetsSvg, ParsesAsXmlAndReproducesEveryOutline) {
  const FabricationResult r = fabricate(mixed_mesh(), {.sheet_width = 4.0, .sheet_height = 3.0, .joint_width = 0.02});
  const SheetLayout& s = r.sheets;
  const std::string svg = write_sheets_svg(s);
  const XmlElement root = XmlReader(svg).document();
  ASSERT_EQ(root.name, "svg");
  EXPECT_EQ(std::stod(root.attr.at("width")), 4.0);
  ASSERT_EQ(int(root.children.size()), s.num_sheets);
  std::map<int, const SheetPart*> by_id;
  for (const auto& p : s.parts) by_id[p.id] = &p;
  size_t polygons = 0, labels = 0;
  for (int k = 0; k < s.num_sheets; ++k) {
    const XmlElement& g = root.children[k];
    EXPECT_EQ(g.attr.at("id"), "sheet-" + std::to_string(k));
    const std::vector<double> t = numbers(g.attr.at("transform"));  // translate(0 Y) scale(1 -1)
    ASSERT_EQ(t.size(), 4u);
    EXPECT_EQ(t[0], 0.0);
    EXPECT_EQ(t[3], -1.0);
    for (const XmlElement& e : g.children) {
      if (e.name == "rect") continue;
      const SheetPart& part = *by_id.at(std::stoi(e.attr.at("data-panel")));
      EXPECT_EQ(part.sheet, k);
      if (e.name == "polygon") {
        ++polygons;
        EXPECT_EQ(e.attr.at("id"), "panel-" + std::to_string(part.id));
        const std::vector<double> xy = numbers(e.attr.at("points"));
        ASSERT_EQ(xy.size(), 2 * part.outline.size());
        for (size_t i = 0; i < part.outline.size(); ++i)
          EXPECT_NEAR((Vec2(xy[2 * i], xy[2 * i + 1]) - part.outline[i]).norm(), 0, 1e-9);
      } else {
        ASSERT_EQ(e.name, "text");
        ++labels;
        EXPECT_EQ(e.text, std::to_string(part.id));
        const std::vector<double> at = numbers(e.attr.at("transform"));
        EXPECT_NEAR((Vec2(at[0], at[1]) - part.offset).norm(), 0, 1e-9);
      }
    }
  }
  EXPECT_EQ(polygons, s.parts.size());
  EXPECT_EQ(labels, s.parts.size());
  EXPECT_THROW(XmlReader(svg.substr(0, svg.size() - 8)).document(), std::exception);  // the reader can fail
}

// ---- DXF: group code / value pairs back into polylines and texts per layer.
struct DxfEntity {
  std::string type, layer, text;
  std::vector<Vec2> points;  // POLYLINE: its vertices; TEXT: the insertion point
  int flags = 0;
};

std::vector<DxfEntity> read_dxf(const std::string& dxf) {
  std::istringstream in(dxf);
  std::vector<std::pair<int, std::string>> pairs;
  for (std::string code, value; std::getline(in, code) && std::getline(in, value);) pairs.emplace_back(std::stoi(code), value);
  EXPECT_EQ(pairs.back(), (std::pair<int, std::string>{0, "EOF"}));
  std::vector<DxfEntity> out;
  bool in_entities = false, in_polyline = false;
  double x = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const auto& [c, v] = pairs[i];
    if (c == 2 && v == "ENTITIES") in_entities = true;
    if (!in_entities) continue;
    if (c == 0) {
      if (v == "POLYLINE" || v == "TEXT") {
        out.push_back({v, "", "", {}, 0});
        in_polyline = v == "POLYLINE";
      } else if (v == "SEQEND") {
        in_polyline = false;
      } else if (v == "VERTEX") {
        EXPECT_TRUE(in_polyline);
        out.back().points.emplace_back();
      }
      continue;
    }
    if (out.empty()) continue;
    DxfEntity& e = out.back();
    if (c == 8 && e.layer.empty()) e.layer = v;
    if (c == 70) e.flags = std::stoi(v);
    if (c == 1) e.text = v;
    const bool vertex_point = e.type == "POLYLINE" && !e.points.empty();
    const bool text_point = e.type == "TEXT";
    if (c == 10) x = std::stod(v);
    if (c == 20 && vertex_point) e.points.back() = Vec2(x, std::stod(v));
    if (c == 20 && text_point && e.points.empty()) e.points.emplace_back(x, std::stod(v));
  }
  return out;
}

TEST(FabricateSheetsDxf, ReadsBackEveryOutlineAndLabel) {
  const FabricationResult r = fabricate(mixed_mesh(), {.sheet_width = 4.0, .sheet_height = 3.0});
  const SheetLayout& s = r.sheets;
  const std::string dxf = write_sheets_dxf(s);
  EXPECT_NE(dxf.find("AC1009"), std::string::npos);
  const std::vector<DxfEntity> all = read_dxf(dxf);
  std::vector<DxfEntity> borders, panels, labels;
  for (const auto& e : all) (e.layer == "SHEETS" ? borders : e.layer == "PANELS" ? panels : labels).push_back(e);
  ASSERT_EQ(int(borders.size()), s.num_sheets);
  ASSERT_EQ(panels.size(), s.parts.size());
  ASSERT_EQ(labels.size(), s.parts.size());
  const double pitch = s.width + s.spacing;  // sheet k is shifted right by k × pitch
  for (size_t i = 0; i < s.parts.size(); ++i) {
    const SheetPart& p = s.parts[i];
    EXPECT_EQ(panels[i].type, "POLYLINE");
    EXPECT_EQ(panels[i].flags & 1, 1);  // closed
    ASSERT_EQ(panels[i].points.size(), p.outline.size());
    for (size_t k = 0; k < p.outline.size(); ++k)
      EXPECT_NEAR((panels[i].points[k] - Vec2(p.sheet * pitch, 0) - p.outline[k]).norm(), 0, 1e-9);
    EXPECT_EQ(labels[i].type, "TEXT");
    EXPECT_EQ(labels[i].text, std::to_string(p.id));
    ASSERT_EQ(labels[i].points.size(), 1u);
    EXPECT_NEAR((labels[i].points[0] - Vec2(p.sheet * pitch, 0) - p.offset).norm(), 0, 1e-9);
  }
  EXPECT_NEAR(borders.back().points[2].x(), (s.num_sheets - 1) * pitch + s.width, 1e-9);
}

TEST(FabricateSheetsFiles, ByExtension) {
  const FabricationResult r = fabricate(test::cylinder_rings(1.0, 6, {0.0, 1.0}));
  EXPECT_EQ(sheet_format_from_path("a/b.SVG"), SheetFormat::Svg);
  EXPECT_EQ(sheet_format_from_path("b.dxf"), SheetFormat::Dxf);
  EXPECT_EQ(sheet_format_from_path("b.pdf"), SheetFormat::Unknown);
  const auto dir = std::filesystem::temp_directory_path();
  write_sheets((dir / "fabricate_sheets_test.dxf").string(), r.sheets);
  std::ifstream in(dir / "fabricate_sheets_test.dxf");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), write_sheets_dxf(r.sheets));
  EXPECT_THROW(write_sheets((dir / "x.pdf").string(), r.sheets), InvalidInput);
}

}  // namespace
