#include "core/mesh/mesh_precheck.h"

#include "core/util/input_error.h"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

namespace cw::core {
namespace {

/** More than this many elements is refused outright: no real mesh comes near it, and counts
 *  must fit the int indices the readers use. */
constexpr std::uint64_t kMaxElements = 1u << 30;
/** The fewest bytes an ASCII OFF vertex ("0 0 0\n") and face ("3 0 1 2\n") can take. */
constexpr std::uint64_t kMinOffVertexBytes = 6, kMinOffFaceBytes = 8;
constexpr std::uint64_t kStlHeaderBytes = 84, kStlTriangleBytes = 50;

[[noreturn]] void refuse(const std::string& file, const std::string& what) { throw InputError(file + ": " + what); }

std::uint64_t parseCount(const std::string& token, const std::string& file, const std::string& what) {
  if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos)
    refuse(file, what + " '" + token + "' is not a count");
  if (token.size() > 12 || std::stoull(token) > kMaxElements)
    refuse(file, what + " " + token + " is more than " + std::to_string(kMaxElements) + " (not a mesh this program can hold)");
  return std::stoull(token);
}

struct PlyProperty {
  bool list = false;
  int countBytes = 0, itemBytes = 0;  // for a scalar: itemBytes
  std::string name;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  std::size_t bodyStart = 0;
  int bodyLine = 0;  // 1-based line number of the first body line
};

int plyTypeBytes(const std::string& t, const std::string& file) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  refuse(file, "unknown PLY property type '" + t + "'");
}

PlyHeader readPlyHeader(const std::string& bytes, const std::string& file) {
  if (bytes.compare(0, 3, "ply") != 0) refuse(file, "not a readable .ply file (it does not start with 'ply')");
  PlyHeader h;
  std::size_t pos = 0;
  for (int lineNo = 1; pos < bytes.size(); ++lineNo) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    std::istringstream line(bytes.substr(pos, end - pos));
    pos = end + 1;
    std::string word;
    line >> word;
    if (word == "format") line >> h.format;
    else if (word == "element") {
      PlyElement e;
      std::string count;
      line >> e.name >> count;
      e.count = parseCount(count, file, "the header's " + e.name + " count");
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) refuse(file, "line " + std::to_string(lineNo) + ": a PLY property before any element");
      PlyProperty p;
      std::string type;
      line >> type;
      if (type == "list") {
        std::string countType, itemType;
        line >> countType >> itemType;
        p.list = true;
        p.countBytes = plyTypeBytes(countType, file);
        p.itemBytes = plyTypeBytes(itemType, file);
      } else {
        p.itemBytes = plyTypeBytes(type, file);
      }
      line >> p.name;
      h.elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      h.bodyStart = pos;
      h.bodyLine = lineNo + 1;
      return h;
    }
  }
  refuse(file, "the PLY header has no end_header line");
}

std::vector<std::string> tokens(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

/** Every element instance on its own line, with exactly the values its properties call for. */
void walkAsciiPly(const std::string& bytes, const PlyHeader& h, const std::string& file) {
  std::size_t pos = h.bodyStart;
  int lineNo = h.bodyLine - 1;
  for (const PlyElement& e : h.elements)
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::vector<std::string> values;
      while (values.empty()) {  // blank lines are forgiven
        if (pos >= bytes.size())
          refuse(file, "the file ends after " + std::to_string(i) + " of the " + std::to_string(e.count) + " " + e.name +
                           " lines the header declares");
        std::size_t end = bytes.find('\n', pos);
        if (end == std::string::npos) end = bytes.size();
        values = tokens(bytes.substr(pos, end - pos));
        pos = end + 1;
        ++lineNo;
      }
      std::size_t at = 0;
      const std::string where = "line " + std::to_string(lineNo) + " (" + e.name + " " + std::to_string(i) + ")";
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          ++at;
          continue;
        }
        if (at >= values.size()) break;
        const std::uint64_t n = parseCount(values[at], file, where + ": the list length");
        at += 1 + n;
      }
      if (at != values.size())
        refuse(file, where + " has " + std::to_string(values.size()) + " values, but the header's properties call for " +
                         (at > values.size() ? "at least " : "") + std::to_string(at));
    }
}

std::uint64_t readUnsigned(const char* p, int bytes, bool bigEndian) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) {
    const auto byte = static_cast<unsigned char>(p[bigEndian ? k : bytes - 1 - k]);
    v = (v << 8) | byte;
  }
  return v;
}

/** The binary body holds every element: the walk never reads past the end. */
void walkBinaryPly(const std::string& bytes, const PlyHeader& h, const std::string& file) {
  const bool big = h.format == "binary_big_endian";
  std::uint64_t pos = h.bodyStart;
  for (const PlyElement& e : h.elements) {
    std::uint64_t fixed = 0;  // bytes of each instance before any list items
    for (const PlyProperty& p : e.properties) fixed += p.list ? p.countBytes : p.itemBytes;
    if (e.count * fixed > bytes.size() - std::min<std::uint64_t>(pos, bytes.size()))
      refuse(file, "the header declares " + std::to_string(e.count) + " " + e.name + " elements, more than the " +
                       std::to_string(bytes.size()) + "-byte file can hold");
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          pos += static_cast<std::uint64_t>(p.itemBytes);
          continue;
        }
        if (pos + static_cast<std::uint64_t>(p.countBytes) > bytes.size()) break;
        pos += static_cast<std::uint64_t>(p.countBytes) +
               readUnsigned(bytes.data() + pos, p.countBytes, big) * static_cast<std::uint64_t>(p.itemBytes);
      }
    if (pos > bytes.size()) refuse(file, "the file ends inside its " + e.name + " elements");
  }
}

void precheckPly(const std::string& bytes, const std::string& file) {
  const PlyHeader h = readPlyHeader(bytes, file);
  if (h.format == "ascii") walkAsciiPly(bytes, h, file);
  else if (h.format == "binary_little_endian" || h.format == "binary_big_endian") walkBinaryPly(bytes, h, file);
  else refuse(file, "unknown PLY format '" + h.format + "'");
}

void precheckOff(const std::string& bytes, const std::string& file) {
  std::istringstream in(bytes);
  std::string first;
  in >> first;
  const bool binary = bytes.find("BINARY") != std::string::npos && bytes.find("BINARY") < 64;
  if (binary) in >> first;  // "BINARY"
  std::vector<std::string> counts;
  for (std::string t; counts.size() < 2 && in >> t;) {
    if (t[0] == '#') {
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    counts.push_back(t);
  }
  if (counts.size() < 2) refuse(file, "the OFF header has no vertex and face counts");
  if (binary) return;  // OpenMesh reads binary counts itself; the size bound below is for text
  const std::uint64_t nv = parseCount(counts[0], file, "the header's vertex count");
  const std::uint64_t nf = parseCount(counts[1], file, "the header's face count");
  if (nv * kMinOffVertexBytes + nf * kMinOffFaceBytes > bytes.size())
    refuse(file, "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                     " faces, more than the " + std::to_string(bytes.size()) + "-byte file can hold");
}

void precheckBinaryStl(const std::string& bytes, const std::string& file) {
  if (bytes.size() < kStlHeaderBytes) refuse(file, "too short for a binary STL (no triangle count)");
  const std::uint64_t n = readUnsigned(bytes.data() + 80, 4, false);
  if (kStlHeaderBytes + n * kStlTriangleBytes > bytes.size())
    refuse(file, "the header declares " + std::to_string(n) + " triangles, more than the " +
                     std::to_string(bytes.size()) + "-byte file can hold");
}

}  // namespace

void precheckMeshBytes(const std::string& bytes, const std::string& ext, const std::string& file) {
  if (ext == "ply") precheckPly(bytes, file);
  else if (ext == "off") precheckOff(bytes, file);
  else if (ext == "stl" && (bytes.compare(0, 5, "solid") != 0 || bytes.find("facet") == std::string::npos))
    precheckBinaryStl(bytes, file);
}

}  // namespace cw::core
