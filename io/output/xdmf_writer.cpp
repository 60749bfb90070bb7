// XDMF 3 text for snapshot groups: Polyvertex and Polyline grids in per-entity temporal collections.
#include "io/output/xdmf_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace geospar::io {
namespace {

// Stands in a kept grid for the vertex index's length, which write() fills in (the index
// grows after a grid is rendered). U+001F cannot occur in XML text, so never elsewhere.
constexpr std::string_view vertex_rows_mark = "\x1fvertex_rows\x1f";

std::string xml_escape(const std::string& text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

std::string format_double(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string dimensions(std::int64_t rows, int components) {
  return components == 1 ? std::to_string(rows) : std::to_string(rows) + " " + std::to_string(components);
}

std::string number_type(bool integer) {
  return integer ? R"(NumberType="Int" Precision="8")" : R"(NumberType="Float" Precision="8")";
}

// <DataItem> reading a whole dataset of the HDF5 file.
std::string hdf_item(const std::string& h5_name, const std::string& dataset, std::int64_t rows,
                     const XdmfColumn& column, const std::string& indent) {
  return indent + "<DataItem Dimensions=\"" + dimensions(rows, column.components) + "\" " +
         number_type(column.integer) + " Format=\"HDF\">" + xml_escape(h5_name) + ":" + xml_escape(dataset) +
         "</DataItem>\n";
}

std::string attribute_type(int components) {
  if (components == 1) return "Scalar";
  if (components == 2) return "Vector";  // 2-D vector: the XDMF Reader appends z = 0
  return "Matrix";                       // (rows, components) as it is
}

}  // namespace

void XdmfWriter::add(const XdmfSnapshot& s) {
  if (s.rows == 0) return;  // the XDMF Reader fails on empty heavy data; leave the grid out
  const std::string ind = "      ";
  const std::string base = s.group + "/";
  const std::string index = s.group.substr(s.group.find_last_of('/') + 1);
  std::string grid;
  grid += ind + "<Grid Name=\"" + xml_escape(s.entity + "_" + index) + "\" GridType=\"Uniform\">\n";
  grid += ind + "  <Time Value=\"" + format_double(s.time) + "\"/>\n";
  grid += ind + "  <Information Name=\"step\" Value=\"" + std::to_string(s.step) + "\"/>\n";
  if (s.segments.empty()) {
    if (s.rows > vertex_index_rows_) {
      throw std::logic_error("XdmfWriter: a snapshot of " + std::to_string(s.rows) + " rows and a vertex index of " +
                             std::to_string(vertex_index_rows_));
    }
    const std::string rows = std::to_string(s.rows);
    grid += ind + "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + rows + "\" NodesPerElement=\"1\">\n";
    grid += ind + "    <DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"" + rows + "\" " +
            number_type(true) + ">\n";
    grid += ind + "      <DataItem Dimensions=\"3 1\" NumberType=\"Int\" Format=\"XML\">0 1 " + rows + "</DataItem>\n";
    grid += ind + "      <DataItem Dimensions=\"" + std::string(vertex_rows_mark) + "\" " + number_type(true) +
            " Format=\"HDF\">" + xml_escape(h5_name_) + ":" + vertex_index_dataset + "</DataItem>\n";
    grid += ind + "    </DataItem>\n";
    grid += ind + "  </Topology>\n";
  } else {
    const std::string count = std::to_string(s.segments.size() / 2);
    grid += ind + "  <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + count + "\" NodesPerElement=\"2\">\n";
    grid += ind + "    <DataItem Dimensions=\"" + count + " 2\" " + number_type(true) + " Format=\"XML\">";
    for (std::size_t k = 0; k < s.segments.size(); ++k) {
      if (k > 0) grid += ' ';
      grid += std::to_string(s.segments[k]);
    }
    grid += "</DataItem>\n" + ind + "  </Topology>\n";
  }
  grid += ind + "  <Geometry GeometryType=\"XY\">\n";
  grid += hdf_item(h5_name_, base + s.position_column, s.rows, XdmfColumn{s.position_column, 2, false}, ind + "    ");
  grid += ind + "  </Geometry>\n";
  for (const XdmfColumn& column : s.columns) {
    if (column.name == s.position_column) continue;
    grid += ind + "  <Attribute Name=\"" + xml_escape(column.name) + "\" AttributeType=\"" +
            attribute_type(column.components) + "\" Center=\"Node\">\n";
    grid += hdf_item(h5_name_, base + column.name, s.rows, column, ind + "    ");
    grid += ind + "  </Attribute>\n";
  }
  for (const std::string& name : s.cell_columns) {
    grid += ind + "  <Attribute Name=\"" + xml_escape(name) + "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
    grid += hdf_item(h5_name_, s.cell_group + "/" + name, static_cast<std::int64_t>(s.segments.size() / 2),
                     XdmfColumn{name, 1, false}, ind + "    ");
    grid += ind + "  </Attribute>\n";
  }
  grid += ind + "</Grid>\n";

  const auto found = std::find(entities_.begin(), entities_.end(), s.entity);
  if (found == entities_.end()) {
    entities_.push_back(s.entity);
    grids_.emplace_back();
    grids_.back().push_back(std::move(grid));
  } else {
    grids_[static_cast<std::size_t>(found - entities_.begin())].push_back(std::move(grid));
  }
}

void XdmfWriter::write(const std::string& xdmf_path) const {
  std::string text;
  text += "<?xml version=\"1.0\" ?>\n";
  text += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
  text += "<Xdmf Version=\"3.0\">\n";
  text += "  <Domain>\n";
  for (std::size_t e = 0; e < entities_.size(); ++e) {
    text +=
        "    <Grid Name=\"" + xml_escape(entities_[e]) + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const std::string& grid : grids_[e]) {
      std::size_t from = 0;
      for (auto at = grid.find(vertex_rows_mark); at != std::string::npos; at = grid.find(vertex_rows_mark, from)) {
        text.append(grid, from, at - from);
        text += std::to_string(vertex_index_rows_);
        from = at + vertex_rows_mark.size();
      }
      text.append(grid, from);
    }
    text += "    </Grid>\n";
  }
  text += "  </Domain>\n";
  text += "</Xdmf>\n";

  const std::string temporary = xdmf_path + ".tmp";
  const auto fail = [&](const char* what) {
    throw std::runtime_error("XDMF " + xdmf_path + ": " + what + " failed: " + std::strerror(errno));
  };
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(temporary.c_str(), "w"));
  if (!file) fail("fopen");
  if (std::fwrite(text.data(), 1, text.size(), file.get()) != text.size()) fail("fwrite");
  if (std::fclose(file.release()) != 0) fail("fclose");
  if (std::rename(temporary.c_str(), xdmf_path.c_str()) != 0) fail("rename");
}

void XdmfWriter::save(core::ByteWriter& out) const {
  out.put(static_cast<std::uint64_t>(entities_.size()));
  for (std::size_t e = 0; e < entities_.size(); ++e) {
    out.put(entities_[e]);
    out.put(static_cast<std::uint64_t>(grids_[e].size()));
    for (const std::string& grid : grids_[e]) out.put(grid);
  }
}

void XdmfWriter::restore(core::ByteReader& in) {
  entities_.clear();
  grids_.clear();
  const auto entities = in.get<std::uint64_t>();
  if (entities > in.left()) in.fail("more XDMF entities than bytes");
  for (std::uint64_t e = 0; e < entities; ++e) {
    entities_.emplace_back();
    in.get(entities_.back());
    const auto grids = in.get<std::uint64_t>();
    if (grids > in.left()) in.fail("more XDMF grids than bytes");
    grids_.emplace_back(static_cast<std::size_t>(grids));
    for (std::string& grid : grids_.back()) in.get(grid);
  }
}

}  // namespace geospar::io
