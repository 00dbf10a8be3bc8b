// Shape files: TOML, one outline per file (format in docs/shapes.md).
// Reading is strict (unknown keys are errors, so typos do not pass
// silently); every error names the file, the line and the key.
#include "geometry/shape_io.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "geometry/input_error.hpp"

namespace sg::geom {
namespace {

// ---------------------------------------------------------------------------
// Outline checks shared by the reader and the writer: "" when valid.

// All vertices on one line (or coincident): the polygon has no area.
bool degenerate(const Contour& c) {
  const Vec2 p0 = c.front();
  Vec2 far = p0;
  for (const Vec2& v : c)
    if ((v - p0).squaredNorm() > (far - p0).squaredNorm()) far = v;
  const double len = (far - p0).norm();
  if (len == 0) return true;
  const Vec2 u = (far - p0) / len;
  for (const Vec2& v : c)
    if (std::abs(u.x() * (v - p0).y() - u.y() * (v - p0).x()) > 1e-12 * len) return false;
  return true;
}

std::string outline_problem(const Contour& c) {
  if (c.size() < 3) return "fewer than 3 vertices";
  for (const Vec2& v : c)
    if (!v.allFinite()) return "non-finite vertex coordinate";
  // Collinear first: a degenerate outline is also "not simple" to CGAL, but
  // "zero area" says what is wrong.
  if (degenerate(c)) return "outline has zero area";
  if (!is_simple(c)) return "outline is not simple (self-intersecting or repeated vertices)";
  return "";
}

// Counter-clockwise and centred on the centroid: the body frame.
Contour body_frame(const Contour& c) {
  Contour out = counterclockwise(c);
  const Vec2 g = polygon_props(out).centroid;
  for (Vec2& v : out) v -= g;
  return out;
}

// ---------------------------------------------------------------------------
// Writing

// Shortest representation that reads back to the same double, always in
// TOML float syntax.
std::string toml_float(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "n": inf/nan never reach here
  return s;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", u);
      out += esc;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string format_shape(const ShapeFile& s, const Contour& outline, const ShapeDescriptors& d) {
  std::ostringstream o;
  o << "# softgrain shape file v1: a rigid grain outline in its body frame (metres)\n"
    << "[shape]\n"
    << "name = " << toml_string(s.name) << "\n"
    << "units = \"m\"\n"
    << "source = " << toml_string(s.source) << "\n"
    << "seed = " << s.seed << "\n"
    << "# counter-clockwise, centroid at the origin [m]\n"
    << "vertices = [\n";
  for (const Vec2& v : outline) o << "  [" << toml_float(v.x()) << ", " << toml_float(v.y()) << "],\n";
  o << "]\n\n"
    << "[descriptors]  # measured by softgrain describe(), for information\n"
    << "roundness = " << toml_float(d.roundness) << "\n"
    << "sphericity = " << toml_float(d.sphericity) << "\n"
    << "aspect_ratio = " << toml_float(d.aspect_ratio) << "\n"
    << "convexity = " << toml_float(d.convexity) << "\n"
    << "equivalent_diameter = " << toml_float(d.equivalent_diameter) << "  # [m]\n"
    << "area = " << toml_float(d.area) << "  # [m^2]\n"
    << "perimeter = " << toml_float(d.perimeter) << "  # [m]\n"
    << "inscribed_radius = " << toml_float(d.inscribed_radius) << "  # [m]\n"
    << "circumscribed_radius = " << toml_float(d.circumscribed_radius) << "  # [m]\n"
    << "corner_count = " << d.corner_count << "\n";
  return o.str();
}

// ---------------------------------------------------------------------------
// Reading

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(long line, const std::string& key, const std::string& what) const {
    throw InputError(path_, line, key, what);
  }

  toml::table parse() const {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec)) fail(0, "", "cannot open shape file (no such file)");
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail(0, "", "cannot open shape file");
    std::ostringstream text;
    text << in.rdbuf();
    try {
      return toml::parse(text.str(), path_);
    } catch (const toml::parse_error& e) {
      fail(static_cast<long>(e.source().begin.line), "", "TOML parse error: " + std::string(e.description()));
    }
  }

  // Keys outside `allowed` are errors (prefix names the table).
  void reject_unknown(const toml::table& t, std::initializer_list<std::string_view> allowed,
                      const std::string& prefix) const {
    for (const auto& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail(static_cast<long>(k.source().begin.line), prefix + std::string(k.str()), "unknown key");
    }
  }

  std::string optional_string(const toml::table& shape, const char* key, std::string fallback) const {
    const toml::node* n = shape.get(key);
    if (!n) return fallback;
    if (!n->is_string()) fail(line_of(*n), std::string("shape.") + key, "must be a string");
    return *n->value<std::string>();
  }

  std::uint64_t seed(const toml::table& shape) const {
    const toml::node* n = shape.get("seed");
    if (!n) return 0;
    if (!n->is_integer() || *n->value<std::int64_t>() < 0)
      fail(line_of(*n), "shape.seed", "must be a non-negative integer");
    return static_cast<std::uint64_t>(*n->value<std::int64_t>());
  }

  Vec2 vertex(const toml::node& n, std::size_t i) const {
    const std::string key = "shape.vertices[" + std::to_string(i) + "]";
    const toml::array* xy = n.as_array();
    if (!xy || xy->size() != 2 || !(*xy)[0].is_number() || !(*xy)[1].is_number())
      fail(line_of(n), key, "must be an array of two numbers [x, y]");
    const Vec2 v(*(*xy)[0].value<double>(), *(*xy)[1].value<double>());
    if (!v.allFinite()) fail(line_of(n), key, "non-finite vertex coordinate");
    return v;
  }

  Contour outline(const toml::table& shape) const {
    const toml::node* n = shape.get("vertices");
    if (!n) fail(line_of(shape), "shape.vertices", "missing (the outline)");
    const toml::array* arr = n->as_array();
    if (!arr) fail(line_of(*n), "shape.vertices", "must be an array of [x, y] pairs");
    Contour c;
    for (std::size_t i = 0; i < arr->size(); ++i) c.push_back(vertex((*arr)[i], i));
    if (const std::string p = outline_problem(c); !p.empty()) fail(line_of(*n), "shape.vertices", p);
    return c;
  }

  ShapeFile read() const {
    const toml::table root = parse();
    reject_unknown(root, {"shape", "descriptors"}, "");
    const toml::node* shape_node = root.get("shape");
    if (!shape_node) fail(0, "shape", "missing [shape] table");
    const toml::table* shape = shape_node->as_table();
    if (!shape) fail(line_of(*shape_node), "shape", "must be a table");
    if (const toml::node* d = root.get("descriptors"); d && !d->is_table())
      fail(line_of(*d), "descriptors", "must be a table");
    reject_unknown(*shape, {"name", "units", "source", "seed", "vertices"}, "shape.");
    if (optional_string(*shape, "units", "m") != "m")
      fail(line_of(*shape->get("units")), "shape.units", "must be \"m\" (outlines are in metres)");
    ShapeFile s;
    s.name = optional_string(*shape, "name", std::filesystem::path(path_).stem().string());
    s.source = optional_string(*shape, "source", "");
    s.seed = seed(*shape);
    s.outline = body_frame(outline(*shape));
    s.descriptors = describe(s.outline);
    return s;
  }

 private:
  std::string path_;
};

}  // namespace

void write_shape_file(const std::string& path, const ShapeFile& s) {
  if (const std::string p = outline_problem(s.outline); !p.empty())
    throw std::invalid_argument("write_shape_file: " + path + ": " + p);
  if (s.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw std::invalid_argument("write_shape_file: " + path + ": seed does not fit a TOML integer");
  const Contour outline = body_frame(s.outline);
  const std::string text = format_shape(s, outline, describe(outline));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("write_shape_file: cannot write " + tmp);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // atomic replacement on POSIX
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write_shape_file: cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

ShapeFile read_shape_file(const std::string& path) { return Reader(path).read(); }

}  // namespace sg::geom
