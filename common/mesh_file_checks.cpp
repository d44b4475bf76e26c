#include "mesh_file_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "error.h"

namespace isolayer {
namespace {

bool is_text(const std::string& bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](unsigned char c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
  });
}

// A number token as a whole (strtod also takes "nan" and "inf", which streams refuse).
bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// CGAL's ASCII STL reader skips words it does not know, so a damaged file can read as a
// different solid (or fail without saying where). Check the grammar line by line:
// solid [name] {facet [normal x y z] / outer loop / vertex x y z (3x) / endloop / endfacet}
// endsolid [name], any number of solids.
void check_ascii_stl(const std::filesystem::path& path) {
  const std::string where = path.string() + ": ";
  std::ifstream in(path, std::ios::binary);
  enum State { Outside, InSolid, InFacet, InLoop, AfterLoop } state = Outside;
  const char* expected[] = {"'solid'", "'facet' or 'endsolid'", "'outer loop'", "'vertex' or 'endloop'", "'endfacet'"};
  std::string line;
  std::size_t number = 0, facets = 0;
  int vertices = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (w.empty()) continue;
    const std::string at = where + "ASCII STL syntax error on line " + std::to_string(number) + ": ";
    const auto numbers = [&](std::size_t from, bool finite) {
      if (w.size() != from + 3) throw InputError(at + "'" + w[0] + "' needs three numbers");
      for (std::size_t k = from; k < w.size(); ++k) {
        double v = 0;
        if (!parse_number(w[k], v)) throw InputError(at + "'" + w[k] + "' is not a number");
        if (finite && !std::isfinite(v))
          throw InputError(where + "non-finite coordinate " + number_text(v) + " on line " + std::to_string(number));
      }
    };
    const std::string& k = w[0];
    if (state == Outside && k == "solid") {
      state = InSolid;
    } else if (state == InSolid && k == "endsolid") {
      state = Outside;
    } else if (state == InSolid && k == "facet") {
      if (w.size() > 1) {
        if (w[1] != "normal") throw InputError(at + "expected 'normal' after 'facet', found '" + w[1] + "'");
        numbers(2, false);  // normals are not used; exporters write nan for degenerate faces
      }
      state = InFacet;
    } else if (state == InFacet && k == "outer" && w.size() == 2 && w[1] == "loop") {
      state = InLoop;
      vertices = 0;
    } else if (state == InLoop && k == "vertex") {
      numbers(1, true);
      ++vertices;
    } else if (state == InLoop && k == "endloop" && w.size() == 1) {
      if (vertices != 3)
        throw InputError(where + "not a triangle mesh: the facet ending on line " + std::to_string(number) + " has " +
                         std::to_string(vertices) + " vertices");
      state = AfterLoop;
    } else if (state == AfterLoop && k == "endfacet" && w.size() == 1) {
      state = InSolid;
      ++facets;
    } else {
      throw InputError(at + "expected " + expected[state] + ", found '" + line.substr(line.find_first_not_of(" \t"), 40) +
                       "'");
    }
  }
  if (state != Outside)
    throw InputError(where + "truncated ASCII STL: it ends on line " + std::to_string(number) + " before 'endsolid'");
}

// A binary STL says how many faces it holds; CGAL's reader trusts it, so check the size
// first, and the coordinates: CGAL merges equal points through a std::map, where a NaN
// compares equal to other points and silently disappears. ASCII STL ("solid" followed by
// text) is checked by check_ascii_stl.
void check_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, 84);
  const auto got = in.gcount();
  const auto size = std::filesystem::file_size(path);
  std::string start(header, header + got);
  const std::size_t first = start.find_first_not_of(" \t\r\n");  // CGAL skips leading white space too
  const bool says_ascii = first != std::string::npos && start.compare(first, 5, "solid") == 0;
  const bool text = is_text(start);
  if (got < 84) {
    if (!says_ascii) throw InputError(path.string() + ": truncated binary STL (" + std::to_string(size) + " bytes)");
    check_ascii_stl(path);
    return;
  }
  std::uint32_t faces = 0;
  std::memcpy(&faces, header + 80, 4);
  const std::uint64_t expected = 84 + 50ull * faces;
  if (expected != size) {
    if (says_ascii && text) {
      check_ascii_stl(path);
      return;
    }
    throw InputError(path.string() + ": " + (size < expected ? "truncated binary STL: " : "binary STL ") + "header says " +
                     std::to_string(faces) + " faces (" + std::to_string(expected) + " bytes) but the file has " +
                     std::to_string(size) + " bytes");
  }
  // A binary STL even if its header starts with "solid".
  char record[50];
  for (std::uint32_t f = 0; f < faces && in.read(record, 50); ++f) {
    float xyz[9];
    std::memcpy(xyz, record + 12, sizeof xyz);  // after the normal
    for (float v : xyz)
      if (!std::isfinite(v))
        throw InputError(path.string() + ": non-finite coordinate " + number_text(v) + " in face " + std::to_string(f));
  }
}


std::string file_start(const std::filesystem::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

struct Sniffed {
  std::string ext;   // the extension the content belongs to
  std::string name;  // "a binary STL"
};

// What the first bytes say the file is, whatever its name; nullopt when they do not say
// (OBJ has no signature). Each rule is one a file of another format cannot meet.
std::optional<Sniffed> sniff_format(const std::filesystem::path& path) {
  const std::string start = file_start(path, 512);
  const std::uint64_t size = std::filesystem::file_size(path);
  const std::size_t first = start.find_first_not_of(" \t\r\n");
  const std::string text = first == std::string::npos ? std::string() : start.substr(first);
  if (start.rfind("ply\n", 0) == 0 || start.rfind("ply\r\n", 0) == 0) return Sniffed{".ply", "a PLY file"};
  static const std::regex off_header("^(ST)?C?N?4?n?OFF(\\s|$)[^]*");
  if (std::regex_match(text.substr(0, 16), off_header)) return Sniffed{".off", "an OFF file"};
  if (text.rfind("solid", 0) == 0 && is_text(start) && start.find("facet") != std::string::npos)
    return Sniffed{".stl", "an ASCII STL"};
  if (size >= 84 && start.size() >= 84) {
    std::uint32_t faces = 0;
    std::memcpy(&faces, start.data() + 80, 4);
    if (size == 84 + 50ull * faces && !is_text(start)) return Sniffed{".stl", "a binary STL"};
  }
  return std::nullopt;
}

std::string format_name(const std::string& ext) {
  if (ext == ".obj") return "an OBJ file";
  if (ext == ".ply") return "a PLY file";
  if (ext == ".off") return "an OFF file";
  return "an STL file";
}

// The header's lines up to end_header, each split into words; `header_bytes` is its length.
std::vector<std::vector<std::string>> ply_header(const std::filesystem::path& path, std::uint64_t& header_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::vector<std::string>> lines;
  std::string line;
  header_bytes = 0;
  while (std::getline(in, line) && lines.size() < 10000) {
    header_bytes += line.size() + 1;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    lines.push_back(w);
    if (!w.empty() && w[0] == "end_header") return lines;
  }
  throw InputError(path.string() + ": PLY header has no 'end_header' line");
}

// PLY (ascii or binary): every property of a known type, and the declared element counts
// no larger than the bytes after the header can hold (CGAL allocates for the counts first).
void check_ply(const std::filesystem::path& path) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},  {"short", 2},   {"ushort", 2},  {"int16", 2},
      {"uint16", 2}, {"int", 4},   {"uint", 4},  {"int32", 4},  {"uint32", 4},  {"float", 4},   {"float32", 4},
      {"double", 8}, {"float64", 8}};
  const std::string where = path.string() + ": ";
  std::uint64_t header_bytes = 0;
  const auto lines = ply_header(path, header_bytes);
  bool ascii = true;
  long double needed = 0, count = 0, per_item = 0;  // bytes the data needs at least (long double: no overflow)
  std::string element;
  const auto close_element = [&] { needed += count * per_item; };
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const auto& w = lines[n];
    const std::string on = " on line " + std::to_string(n + 1);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info" || w[0] == "end_header") continue;
    if (w[0] == "format") {
      if (w.size() < 2 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        throw InputError(where + "unknown PLY format '" + (w.size() > 1 ? w[1] : "") + "'" + on);
      ascii = w[1] == "ascii";
    } else if (w[0] == "element") {
      close_element();
      char* end = nullptr;
      count = w.size() == 3 ? static_cast<long double>(std::strtoull(w[2].c_str(), &end, 10)) : -1;
      if (w.size() != 3 || *end || w[2][0] == '-') throw InputError(where + "PLY element needs a name and a count" + on);
      element = w[1];
      per_item = 0;
    } else if (w[0] == "property") {
      // (CGAL's reader adds it to the last element, even when there is none: found by fuzzing.)
      if (element.empty()) throw InputError(where + "PLY property before any element" + on);
      const bool list = w.size() == 5 && w[1] == "list";
      if (!(list || w.size() == 3)) throw InputError(where + "PLY property needs a type and a name" + on);
      for (std::size_t k = 1; k + 1 < w.size(); ++k)
        if (!(list && k == 1) && !sizes.count(w[k]))
          throw InputError(where + "unknown PLY property type '" + w[k] + "'" + on);
      per_item += ascii ? 2 : sizes.at(w[list ? 2 : 1]);  // a digit and a separator; a list's count alone
    } else {
      throw InputError(where + "PLY header: unexpected '" + w[0] + "'" + on);
    }
  }
  close_element();
  const std::uint64_t data = std::filesystem::file_size(path) - header_bytes;
  if (needed > static_cast<long double>(data)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "the PLY header declares more elements than the file holds (at least %.0Lf bytes of "
                  "data, %llu follow the header)", needed, static_cast<unsigned long long>(data));
    throw InputError(where + msg);
  }
}

// OFF: the counts on the header no larger than the file can hold (ASCII: "x y z" is at
// least 6 bytes, a face "3 a b c" 8).
void check_off(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string word;
  in >> word;
  if (word.find("OFF") == std::string::npos || word.find('n') != std::string::npos || word.find('4') != std::string::npos)
    return;  // dimension-prefixed variants: CGAL's reader judges them
  std::vector<std::string> counts;
  while (counts.size() < 3 && in >> word) {
    if (word == "BINARY") return;
    if (word[0] == '#') {
      std::getline(in, word);
      continue;
    }
    counts.push_back(word);
  }
  unsigned long long n[3] = {0, 0, 0};
  for (std::size_t k = 0; k < counts.size(); ++k) {
    char* end = nullptr;
    n[k] = std::strtoull(counts[k].c_str(), &end, 10);
    if (*end || counts[k][0] == '-')
      throw InputError(path.string() + ": OFF header: '" + counts[k] + "' is not a count (expected vertices faces edges)");
  }
  const std::uint64_t size = std::filesystem::file_size(path);
  if (6.0L * n[0] + 8.0L * n[1] > static_cast<long double>(size))
    throw InputError(path.string() + ": the OFF header declares " + std::to_string(n[0]) + " vertices and " +
                     std::to_string(n[1]) + " faces, more than the " + std::to_string(size) + "-byte file can hold");
}

}  // namespace

void check_mesh_file(const std::filesystem::path& path, const std::string& ext) {
  if (const auto content = sniff_format(path); content && content->ext != ext)
    throw InputError(path.string() + ": is " + content->name + ", not " + format_name(ext) + " (its extension says " +
                     ext + ")");
  if (ext == ".stl") check_stl(path);
  if (ext == ".ply") check_ply(path);
  if (ext == ".off") check_off(path);
}

// CGAL's OBJ reader gives up without saying why (on "nan", on 'l' elements, on a file
// with no faces...); find the first problem for the message, or "" if none is seen.
std::string obj_problem(const std::filesystem::path& path) {
  static const std::set<std::string> known = {
      "v", "vt", "vn", "f", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp",
      "mtllib", "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2",
      "q0_2", "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res"};
  std::ifstream in(path, std::ios::binary);
  std::string line, unsupported;
  std::size_t number = 0, vertices = 0, faces = 0, lines = 0;
  long largest = 0, largest_line = 0;  // the largest vertex number a face refers to
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    const std::string on = " on line " + std::to_string(number);
    if (key == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string t;
        double v = 0;
        if (!(words >> t)) return "vertex " + std::to_string(vertices) + on + " has fewer than 3 coordinates";
        if (!parse_number(t, v)) return "'" + t + "'" + on + " is not a number";
        if (!std::isfinite(v))
          return "non-finite coordinate " + number_text(v) + " at vertex " + std::to_string(vertices) + on;
      }
      ++vertices;
    } else if (key == "f") {
      ++faces;
      for (std::string t; words >> t;) {
        const long i = std::strtol(t.c_str(), nullptr, 10);  // "7", "7/1" or "7/1/3"
        if (i > largest) largest = i, largest_line = static_cast<long>(number);
      }
    } else if (key == "l") {
      ++lines;
    } else if (!known.count(key) && unsupported.empty()) {
      unsupported = "unsupported OBJ element '" + key + "'" + on;
    }
  }
  if (faces == 0)
    return "not a triangle mesh: no faces, only " + std::to_string(vertices) + " vertices" +
           (lines ? " and " + std::to_string(lines) + " line elements ('l')" : std::string());
  if (largest > static_cast<long>(vertices))
    return "the face on line " + std::to_string(largest_line) + " refers to vertex " + std::to_string(largest) +
           " of " + std::to_string(vertices);
  if (lines) return "line elements ('l') are not supported in a solid";
  return unsupported;
}


}  // namespace isolayer
