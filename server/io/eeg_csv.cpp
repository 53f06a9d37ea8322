#include "server/io/eeg_csv.h"

#include <fstream>
#include <stdexcept>

#include "server/io/csv_rows.h"

namespace st::server {

analytics::EegSignals ReadEegCsv(std::istream& in, const std::string& source) {
  analytics::EegSignals eeg;
  ForEachCsvRow(in, source, "t_s,attention,meditation", [&](const CsvLine& f) {
    f.expect_columns(3);
    const auto t = f.time_us(0, "t_s");
    if (!eeg.t_us.empty() && t <= eeg.t_us.back()) f.fail(0, "t_s", "must increase");
    const double att = f.number(1, "attention"), med = f.number(2, "meditation");
    if (att < 0 || att > 100) f.fail(1, "attention", "must be in 0..100");
    if (med < 0 || med > 100) f.fail(2, "meditation", "must be in 0..100");
    eeg.t_us.push_back(t);
    eeg.attention.push_back(att);
    eeg.meditation.push_back(med);
  });
  if (eeg.t_us.size() < 2) throw std::invalid_argument(source + ": needs the header and at least 2 rows");
  return eeg;
}

analytics::EegSignals ReadEegCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadEegCsv(in, path.string());
}

}  // namespace st::server
