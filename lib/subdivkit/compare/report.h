#pragma once

#include "subdivkit/compare/sweep.h"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace subdivkit::compare {

enum class Format { table, csv, json };

/// \throw core::InvalidInput naming the accepted names.
Format parse_format(std::string_view name);

/// Rows as text. Angles are in degrees, times in milliseconds, area and volume errors are
/// relative (signed fractions; the table shows them in per cent).
///
/// csv: one header line, then one line per row; the columns are listed by csv_columns().
/// json: {"rows": [...]} with the same values nested by topic.
/// table: aligned columns for reading (a subset: counts, errors, quality, and per normal
///        method "vertex max / interior max" angle).
std::string format_rows(std::span<const Row> rows, Format format);

/// One row as a line of the CSV (no newline).
std::string csv_row(const Row& row);

/// The CSV header names for rows measured with these normal methods.
std::vector<std::string> csv_columns(std::span<const NormalMethod> methods);

/// Writes `text` to `path` via a temporary file in the same folder renamed into place; an
/// existing path that is not a regular file (a device such as /dev/null, a pipe) is written
/// in place instead.
/// \throw core::IOError naming the path.
void write_text_file(const std::filesystem::path& path, std::string_view text);

}  // namespace subdivkit::compare
