// smart-trocar poster: designs the ceiling poster for an area and writes its map, art and print file.
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/poster/poster_design.h"
#include "vision/poster/poster_identifiability.h"

namespace {

std::pair<double, double> ParseArea(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    size_t used_w = 0, used_h = 0;
    const double w = std::stod(text.substr(0, x), &used_w), h = std::stod(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument("");
    return {w, h};
  } catch (const std::exception&) {
    throw st::cli::UsageError("--area must be WxH in mm, e.g. 1500x1200; got '" + text + "'");
  }
}

int Poster(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar poster --area WxH --out DIR [--px-per-mm N]",
                     "Designs a poster of coloured crosses for a ceiling area of W x H mm and writes DIR/poster.json "
                     "(the map), DIR/poster.png (the art) and DIR/poster.svg (true scale, for a print shop).");
  args.option("area", "WxH", "ceiling area in mm", "1500x1200")
      .option("out", "DIR", "output folder (created)", std::nullopt, true)
      .option("px-per-mm", "N", "art resolution, pixels per mm", "4")
      .option("cross-mm", "MM", "cross span, arm end to arm end", "140");
  args.parse(argv);
  st::vision::PosterDesignOptions options;
  std::tie(options.area_width_mm, options.area_height_mm) = ParseArea(args.get("area"));
  options.px_per_mm = args.get_double("px-per-mm");
  options.cross_size_mm = args.get_double("cross-mm");
  const st::vision::PosterMap map = st::vision::DesignPoster(options);
  const auto confusable = st::vision::FindConfusablePairs(map);
  if (!confusable.empty())
    throw std::runtime_error("the design has " + std::to_string(confusable.size()) + " confusable cross pairs; refusing to write it");

  const std::filesystem::path out = args.get("out");
  std::filesystem::create_directories(out);
  st::vision::SavePosterMap(map, out / "poster.json");
  const cv::Mat art = st::vision::RenderPosterArt(map);
  if (!cv::imwrite((out / map.png).string(), art)) throw std::runtime_error("cannot write " + (out / map.png).string());
  {
    std::ofstream svg(out / "poster.svg");
    svg << st::vision::PosterSvg(map);
    if (!svg) throw std::runtime_error("cannot write " + (out / "poster.svg").string());
  }
  std::cout << "{\"crosses\": " << map.crosses.size() << ", \"png\": \"" << (out / map.png).string() << "\", \"png_size_px\": ["
            << map.png_width_px << ", " << map.png_height_px << "], \"mm_per_px\": " << map.mm_per_px
            << ", \"confusable_pairs\": 0}\n";
  return 0;
}

const st::cli::RegisterCommand kPoster("", "poster", "design the ceiling poster: map, PNG art and true-scale SVG", Poster);

}  // namespace
