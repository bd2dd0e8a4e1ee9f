#include "dsgx/eval/ply_reader.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <optional>
#include <sstream>

#include "dsgx/core/error.h"
#include "dsgx/core/io.h"

namespace dsgx::eval {
namespace {

enum class Format { kAscii, kLittle, kBig };
enum class Scalar { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

struct Property {
  std::string name;
  Scalar type = Scalar::kF32;
  bool is_list = false;
  Scalar count_type = Scalar::kU8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

std::optional<Scalar> scalarFromName(const std::string& n) {
  if (n == "char" || n == "int8") return Scalar::kI8;
  if (n == "uchar" || n == "uint8") return Scalar::kU8;
  if (n == "short" || n == "int16") return Scalar::kI16;
  if (n == "ushort" || n == "uint16") return Scalar::kU16;
  if (n == "int" || n == "int32") return Scalar::kI32;
  if (n == "uint" || n == "uint32") return Scalar::kU32;
  if (n == "float" || n == "float32") return Scalar::kF32;
  if (n == "double" || n == "float64") return Scalar::kF64;
  return std::nullopt;
}

std::size_t scalarSize(Scalar s) {
  switch (s) {
    case Scalar::kI8: case Scalar::kU8: return 1;
    case Scalar::kI16: case Scalar::kU16: return 2;
    case Scalar::kI32: case Scalar::kU32: case Scalar::kF32: return 4;
    case Scalar::kF64: return 8;
  }
  return 0;
}

// Reads values one by one from the body, in the file's encoding.
class BodyReader {
 public:
  BodyReader(std::string_view body, Format format, const std::string& source)
      : body_(body), format_(format), source_(source),
        text_(format == Format::kAscii ? std::string(body) : std::string()) {}

  double read(Scalar s) {
    if (format_ == Format::kAscii) {
      double v = 0;
      if (!(text_ >> v)) throw InputError(source_ + ": PLY body is truncated or not a number");
      return v;
    }
    const std::size_t n = scalarSize(s);
    if (pos_ + n > body_.size()) throw InputError(source_ + ": PLY body is truncated");
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == Format::kBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    return decode(s, b);
  }

 private:
  static double decode(Scalar s, const unsigned char* b) {
    auto as = [b]<typename T>(T) { T v; std::memcpy(&v, b, sizeof(T)); return static_cast<double>(v); };
    switch (s) {
      case Scalar::kI8: return as(std::int8_t{});
      case Scalar::kU8: return as(std::uint8_t{});
      case Scalar::kI16: return as(std::int16_t{});
      case Scalar::kU16: return as(std::uint16_t{});
      case Scalar::kI32: return as(std::int32_t{});
      case Scalar::kU32: return as(std::uint32_t{});
      case Scalar::kF32: return as(float{});
      case Scalar::kF64: return as(double{});
    }
    return 0.0;
  }

  std::string_view body_;
  Format format_;
  const std::string& source_;
  std::istringstream text_;
  std::size_t pos_ = 0;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
};

Header parseHeader(std::string_view bytes, const std::string& source) {
  const std::size_t end = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply" || end == std::string_view::npos)
    throw InputError(source + ": not a PLY file (no 'ply' magic or no 'end_header')");
  Header h;
  std::size_t nl = bytes.find('\n', end);
  h.body_offset = nl == std::string_view::npos ? bytes.size() : nl + 1;
  std::istringstream in{std::string(bytes.substr(0, end))};
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    auto bad = [&](const std::string& what) {
      return InputError(source + ": PLY header line " + std::to_string(line_no) + ": " + what);
    };
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") h.format = Format::kAscii;
      else if (f == "binary_little_endian") h.format = Format::kLittle;
      else if (f == "binary_big_endian") h.format = Format::kBig;
      else throw bad("unknown format '" + f + "'");
    } else if (word == "element") {
      Element e;
      long long n = -1;
      ls >> e.name >> n;
      if (n < 0) throw bad("bad element count");
      e.count = static_cast<std::size_t>(n);
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) throw bad("property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, vt;
        ls >> ct >> vt >> p.name;
        const auto c = scalarFromName(ct), v = scalarFromName(vt);
        if (!c || !v) throw bad("unknown list types '" + ct + " " + vt + "'");
        p.is_list = true;
        p.count_type = *c;
        p.type = *v;
      } else {
        ls >> p.name;
        const auto v = scalarFromName(t);
        if (!v) throw bad("unknown type '" + t + "'");
        p.type = *v;
      }
      h.elements.back().properties.push_back(p);
    }
  }
  return h;
}

void readVertices(const Element& e, BodyReader& r, ObservedMesh& m) {
  int ix = -1, iy = -1, iz = -1, ic = -1;
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& n = e.properties[k].name;
    if (n == "x") ix = int(k);
    if (n == "y") iy = int(k);
    if (n == "z") iz = int(k);
    if (n == "class_id" || (n == "label" && ic < 0)) ic = int(k);
  }
  std::vector<double> v(e.properties.size());
  for (std::size_t i = 0; i < e.count; ++i) {
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (!p.is_list) {
        v[k] = r.read(p.type);
        continue;
      }
      const auto n = static_cast<std::size_t>(r.read(p.count_type));
      for (std::size_t j = 0; j < n; ++j) r.read(p.type);
    }
    m.vertices.emplace_back(ix >= 0 ? v[ix] : 0.0, iy >= 0 ? v[iy] : 0.0, iz >= 0 ? v[iz] : 0.0);
    if (ic >= 0) {
      const double c = v[ic];
      m.classes.push_back(c >= 0 && c < ObservedMesh::kUnlabelled ? static_cast<std::uint16_t>(c)
                                                                  : ObservedMesh::kUnlabelled);
    }
  }
}

void readFaces(const Element& e, BodyReader& r, ObservedMesh& m, const std::string& source) {
  for (std::size_t i = 0; i < e.count; ++i)
    for (const Property& p : e.properties) {
      const bool indices = p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
      const std::size_t n = p.is_list ? static_cast<std::size_t>(r.read(p.count_type)) : 1;
      std::vector<std::uint32_t> poly;
      for (std::size_t j = 0; j < n; ++j) {
        const double idx = r.read(p.type);
        if (!indices) continue;
        if (idx < 0 || idx >= double(m.vertices.size()))
          throw InputError(source + ": PLY face " + std::to_string(i) + " refers to vertex " +
                           std::to_string(static_cast<long long>(idx)) + " of " +
                           std::to_string(m.vertices.size()));
        poly.push_back(static_cast<std::uint32_t>(idx));
      }
      for (std::size_t j = 1; j + 1 < poly.size(); ++j) m.faces.push_back({poly[0], poly[j], poly[j + 1]});
    }
}

}  // namespace

ObservedMesh parsePlyMesh(std::string_view bytes, const std::string& source) {
  const Header h = parseHeader(bytes, source);
  BodyReader r(bytes.substr(h.body_offset), h.format, source);
  ObservedMesh m;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") {
      readVertices(e, r, m);
    } else if (e.name == "face") {
      readFaces(e, r, m, source);
    } else {
      for (std::size_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) {
          const std::size_t n = p.is_list ? static_cast<std::size_t>(r.read(p.count_type)) : 1;
          for (std::size_t j = 0; j < n; ++j) r.read(p.type);
        }
    }
  }
  return m;
}

ObservedMesh readPlyMesh(const std::filesystem::path& path) {
  return parsePlyMesh(core::readFile(path), path.string());
}

}  // namespace dsgx::eval
