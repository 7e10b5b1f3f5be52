#include "table.h"

#include "atomic_file.h"

#include <H5Cpp.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <string_view>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>

namespace jamscale {

namespace {

// The first line of every CSV table jamscale writes (merge.cc's metadata).
// Format 1 had no checksum line; from 2 on, the line is required. One flipped
// bit cannot turn a '2' into a '1'.
const char kFormatLine[] = "# format: jamscale table ";
bool needs_checksum(const std::string& text) {
  if (text.rfind(kFormatLine, 0) != 0) return false;  // a user's own CSV
  return text.compare(sizeof kFormatLine - 1, 2, "1\n") != 0;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

bool Table::has(const std::string& name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

const std::vector<double>& Table::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw TableError("the table has no column '" + name + "'");
  return data[it - columns.begin()];
}

void Table::add_column(const std::string& name, std::vector<double> values) {
  columns.push_back(name);
  data.push_back(std::move(values));
}

void write_table_csv(const std::string& path, const Table& t) {
  std::ostringstream out;
  for (const auto& [k, v] : t.metadata) {
    std::string one = v;
    std::replace(one.begin(), one.end(), '\n', ' ');
    out << "# " << k << ": " << one << '\n';
  }
  for (std::size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << t.columns[c];
  out << '\n';
  char buf[64];
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      // Shortest form that reads back to the same double.
      const auto res = std::to_chars(buf, buf + sizeof buf, t.data[c][r]);
      out << (c ? "," : "") << std::string_view(buf, res.ptr - buf);
    }
    out << '\n';
  }
  write_file_atomically(path, with_checksum_line(out.str()));
}

void write_table_h5(const std::string& path, const Table& t) {
  write_h5_atomically(path, [&](H5::H5File& file) {
    H5::Group g = file.createGroup("/table");
    const H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
    const H5::DataSpace scalar(H5S_SCALAR);
    for (const auto& [k, v] : t.metadata) g.createAttribute(k, str, scalar).write(str, v);
    std::string cols;
    for (const auto& c : t.columns) cols += (cols.empty() ? "" : ",") + c;
    g.createAttribute("columns", str, scalar).write(str, cols);
    const hsize_t n = t.rows();
    const H5::DataSpace space(1, &n);
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      g.createDataSet(t.columns[c], H5::PredType::NATIVE_DOUBLE, space)
          .write(t.data[c].data(), H5::PredType::NATIVE_DOUBLE);
  });
}

Table read_table_csv(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw TableError(path + ": cannot read the file");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // A table jamscale wrote must carry its checksum; a user's own CSV need not.
  try {
    check_checksum_line(path, text, needs_checksum(text));
  } catch (const FileIntegrityError& e) {
    throw TableError(e.what());
  }
  std::istringstream in(text);
  Table t;
  std::string line;
  long lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string k = line.substr(1, colon - 1), v = line.substr(colon + 1);
        k.erase(0, k.find_first_not_of(' '));
        v.erase(0, v.find_first_not_of(' '));
        if (!k.empty() && k != "checksum") t.metadata.emplace_back(k, v);
      }
      continue;
    }
    const auto fields = split_csv(line);
    if (!header) {
      for (const auto& f : fields) {
        if (f.empty()) throw TableError(path + ": line " + std::to_string(lineno) + ": empty column name");
        if (t.has(f)) throw TableError(path + ": line " + std::to_string(lineno) + ": column '" + f + "' twice");
        t.add_column(f, {});
      }
      header = true;
      continue;
    }
    if (fields.size() != t.columns.size())
      throw TableError(path + ": line " + std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(t.columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(fields[c].c_str(), &end);
      if (fields[c].empty() || end != fields[c].c_str() + fields[c].size())
        throw TableError(path + ": line " + std::to_string(lineno) + ": column '" + t.columns[c] +
                         "': not a number: '" + fields[c] + "'");
      t.data[c].push_back(v);
    }
  }
  if (!header) throw TableError(path + ": empty table (no header row)");
  return t;
}

Table read_table_h5(const std::string& path) {
  std::lock_guard<std::mutex> lock(h5_mutex());
  Table t;
  try {
    H5::Exception::dontPrint();
    H5::H5File file = open_h5_checked(path);
    H5::Group g = file.openGroup("/table");
    const H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
    std::string cols;
    g.openAttribute("columns").read(str, cols);
    for (int a = 0; a < g.getNumAttrs(); ++a) {
      H5::Attribute at = g.openAttribute(static_cast<unsigned>(a));
      const std::string name = at.getName();
      if (name == "columns") continue;
      std::string v;
      at.read(str, v);
      t.metadata.emplace_back(name, v);
    }
    std::stringstream ss(cols);
    std::string c;
    while (std::getline(ss, c, ',')) {
      H5::DataSet ds = g.openDataSet(c);
      hsize_t n = 0;
      ds.getSpace().getSimpleExtentDims(&n);
      std::vector<double> v(n);
      if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
      t.add_column(c, std::move(v));
    }
  } catch (const H5::Exception& e) {
    throw TableError(path + ": not a readable jamscale HDF5 table (" + e.getDetailMsg() + ")");
  } catch (const FileIntegrityError& e) {
    throw TableError(e.what());
  }
  return t;
}

Table read_table(const std::string& path) {
  if (!std::ifstream(path, std::ios::binary)) throw TableError(path + ": cannot read the file");
  return looks_like_h5(path) ? read_table_h5(path) : read_table_csv(path);
}

}  // namespace jamscale
