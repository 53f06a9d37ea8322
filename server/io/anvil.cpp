#include "server/io/anvil.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace st::server {

namespace {

// Value of attribute `name` inside the tag text, or "" when absent.
std::string Attribute(const std::string& tag, const std::string& name) {
  std::size_t pos = 0;
  while ((pos = tag.find(name + "=", pos)) != std::string::npos) {
    if (pos > 0 && tag[pos - 1] != ' ' && tag[pos - 1] != '\t' && tag[pos - 1] != '\n') {
      pos += name.size();
      continue;
    }
    const std::size_t q = pos + name.size() + 1;
    if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\'')) return "";
    const std::size_t close = tag.find(tag[q], q + 1);
    if (close == std::string::npos) return "";
    return tag.substr(q + 1, close - q - 1);
  }
  return "";
}

double Seconds(const std::string& text, const std::string& what, const std::string& source) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v) && v >= 0) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(source + ": " + what + " is not a time in seconds: '" + text + "'");
}

std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

}  // namespace

std::pair<std::string, analytics::PhaseAnnotation> ParseAnvil(const std::string& xml, const std::string& source) {
  if (xml.find("<annotation") == std::string::npos) throw std::invalid_argument(source + ": not an ANVIL file (no <annotation>)");
  std::string id;
  if (const auto v = xml.find("<video"); v != std::string::npos) {
    const std::string src = Attribute(xml.substr(v, xml.find('>', v) - v), "src");
    if (!src.empty()) id = std::filesystem::path(src).stem().string();
  }
  if (id.empty()) {
    const std::string stem = std::filesystem::path(source).stem().string();
    id = stem.substr(0, stem.rfind('_'));
  }
  analytics::PhaseAnnotation ann;
  ann.annotator = source;
  std::size_t pos = 0;
  while ((pos = xml.find("<el", pos)) != std::string::npos) {
    const std::size_t tag_end = xml.find('>', pos);
    if (tag_end == std::string::npos) throw std::invalid_argument(source + ": unterminated <el> element");
    const std::string tag = xml.substr(pos, tag_end - pos);
    const std::size_t close = xml.find("</el>", tag_end);
    if (close == std::string::npos && tag.back() != '/') throw std::invalid_argument(source + ": <el> without </el>");
    const std::string body = close == std::string::npos ? "" : xml.substr(tag_end + 1, close - tag_end - 1);
    const std::string start = Attribute(tag, "start"), end = Attribute(tag, "end");
    if (start.empty() || end.empty()) throw std::invalid_argument(source + ": <el> without start or end");
    std::string phase;
    std::size_t a = 0;
    while ((a = body.find("<attribute", a)) != std::string::npos) {
      const std::size_t ae = body.find('>', a);
      const std::size_t ac = body.find("</attribute>", ae);
      if (ae == std::string::npos || ac == std::string::npos) break;
      if (Attribute(body.substr(a, ae - a), "name") == "step") phase = Trim(body.substr(ae + 1, ac - ae - 1));
      a = ac;
    }
    if (phase.empty()) throw std::invalid_argument(source + ": <el start=\"" + start + "\"> has no step attribute");
    analytics::PhaseSegment seg{phase, Seconds(start, "start", source), Seconds(end, "end", source)};
    if (seg.end_s < seg.start_s) throw std::invalid_argument(source + ": phase '" + phase + "' ends before it starts");
    ann.end_s = std::max(ann.end_s, seg.end_s);
    ann.segments.push_back(seg);
    pos = close == std::string::npos ? tag_end : close;
  }
  if (ann.segments.empty()) throw std::invalid_argument(source + ": no annotated phase (<el> elements)");
  return {id, ann};
}

std::pair<std::string, analytics::PhaseAnnotation> ReadAnvil(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseAnvil(ss.str(), path.string());
}

}  // namespace st::server
