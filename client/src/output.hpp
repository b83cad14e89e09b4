#pragma once
// Output formats and the small text tools they share (aligned tables, CSV cells, numbers).
#include <ostream>
#include <string>
#include <vector>

namespace fourpop::client {

enum class Format { table, json, jsonl, csv };

// The coagulation table's --format name: only `fourpop export` writes it, so it is not a Format
// every command prints (commands/export.cpp reads it from Context::format_name).
inline constexpr const char* kCoagFormat = "coag";

// "table", "json", "jsonl", "csv"; throws CommandError(usage) otherwise ("coag" included,
// naming the command that writes it).
Format parse_format(const std::string& name);
const char* format_name(Format format);

// %.6g: what a person reads in a table.
std::string readable(double value);
// The shortest decimal that reads back as the same double (CSV, machine use).
std::string exact(double value);

// RFC 4180 cell: quoted when it holds a comma, quote or line break.
std::string csv_cell(const std::string& text);
void write_csv_row(std::ostream& out, const std::vector<std::string>& cells);

// A column-aligned text table: text columns left-aligned, number columns right-aligned.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header, std::vector<bool> right_aligned = {});
  void add_row(std::vector<std::string> cells);
  void print(std::ostream& out, const std::string& indent = "") const;
  bool empty() const noexcept { return rows_.empty(); }

 private:
  std::vector<std::string> header_;
  std::vector<bool> right_aligned_;
  std::vector<std::vector<std::string>> rows_;
};

// Columns counted as characters on screen (UTF-8 aware, for φ, Δ, κ in headers).
std::size_t display_width(const std::string& text);

}  // namespace fourpop::client
