// The table of state points: schema, CSV and HDF5 reader and writer. Used by
// both sides of the pipeline (generate writes it, fit reads it); it depends
// on neither.
//
// Schema (docs/data-format.md): one row per (phi, gdot) point, columns
// phi, gdot, T, T_err, S, S_err, P, P_err, omega, omega_err, Z, Z_err, N, D,
// strain, ... ; metadata as key/value strings.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jamscale {

struct TableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[c][row]
  std::vector<std::pair<std::string, std::string>> metadata;

  std::size_t rows() const { return data.empty() ? 0 : data[0].size(); }
  bool has(const std::string& name) const;
  const std::vector<double>& column(const std::string& name) const;  // throws TableError
  void add_column(const std::string& name, std::vector<double> values);
};

// CSV: '#'-comment lines "# key: value" for the metadata, a header row, one
// row per point; numbers in the shortest form that reads back exactly.
void write_table_csv(const std::string& path, const Table& t);
// HDF5: group /table with one 1-D dataset per column and the metadata as
// string attributes; attribute "columns" lists the column order.
void write_table_h5(const std::string& path, const Table& t);

// By content: HDF5 files by their signature, anything else as CSV. Errors
// name the file and, for CSV, the line.
Table read_table(const std::string& path);
Table read_table_csv(const std::string& path);
Table read_table_h5(const std::string& path);

}  // namespace jamscale
