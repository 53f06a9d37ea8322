// Row iteration for headed CSV files of the analytics importers (FLS table, EEG signals): checks the exact
// header, skips blank lines, strips CR, and hands each data row to the caller as a CsvLine.
// Thread-safety: free function; safe from any thread.
#pragma once
#include <functional>
#include <iosfwd>
#include <string>

#include "server/io/csv.h"

namespace st::server {

// Returns the number of data rows; throws std::invalid_argument naming the line of a wrong header and
// "empty file" when there is no header at all.
long long ForEachCsvRow(std::istream& in, const std::string& source, const std::string& header,
                        const std::function<void(const CsvLine&)>& row);

}  // namespace st::server
