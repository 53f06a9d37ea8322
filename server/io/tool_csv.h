// The tool CSV of DESIGN.md ("File formats"):
//   frame,t_s,port,code,instrument,insertion_mm,tilt_deg,roll_deg,tip_x_mm,tip_y_mm,tip_z_mm,confidence
// one row per port per frame; code and instrument empty when the port is empty, numbers empty when unknown.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::server {

struct ToolRow {
  long long frame = 0;
  analytics::InstrumentSample sample;
};

// Parses a tool CSV. Throws std::invalid_argument naming the line and column of the first problem
// (missing or wrong header, wrong column count, non-numeric or non-finite value, time going backwards
// within a port, empty file). `source` names the input in messages.
std::vector<ToolRow> ReadToolCsv(std::istream& in, const std::string& source);
std::vector<ToolRow> ReadToolCsv(const std::filesystem::path& path);

void WriteToolCsvHeader(std::ostream& out);
void WriteToolCsvRow(std::ostream& out, const ToolRow& row);

}  // namespace st::server
