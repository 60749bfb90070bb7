// Comparison of two geospar output files, read serially: structure first (a mismatch
// throws), then values, snapshot rows matched by gid.
#include "io/diff/h5_diff.hpp"

#include "io/output/h5_check.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace geospar::io {
namespace {

// Root attributes that legitimately differ between two runs of one case.
constexpr std::array<std::string_view, 7> run_specific_attributes = {
    "command_line", "ranks", "threads", "deck_path", "git_sha", "version", "resolved_deck"};

// Root groups left out: derived from the rest, not results (/xdmf: the XDMF's vertex index,
// absent from the output of a geospar before it).
constexpr std::array<std::string_view, 1> derived_groups = {"xdmf"};

// ---- reading -------------------------------------------------------------------------

// Switches off HDF5's automatic error-stack printing while alive (for calls whose failure is
// an expected answer, such as opening a file that is not HDF5), and restores it after.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    GEOSPAR_H5(H5Eget_auto2(H5E_DEFAULT, &function_, &data_));
    GEOSPAR_H5(H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr));
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

H5Id open_read_only(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("cannot open " + path + ": no such file");
  hid_t file = H5I_INVALID_HID;
  {
    QuietHdf5Errors quiet;
    file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  if (file < 0) throw std::runtime_error("cannot open " + path + ": not a readable HDF5 file");
  return H5Id{file, H5Fclose};
}

H5Id open_group(hid_t location, const std::string& path) {
  return H5Id{GEOSPAR_H5(H5Gopen2(location, path.c_str(), H5P_DEFAULT)), H5Gclose};
}

// Names of the links in `group`: in creation order where the group indexes it (snapshot and
// time-series groups do), else in name order.
std::vector<std::string> link_names(hid_t group) {
  H5G_info_t info;
  GEOSPAR_H5(H5Gget_info(group, &info));
  H5Id creation{GEOSPAR_H5(H5Gget_create_plist(group)), H5Pclose};
  unsigned order_flags = 0;
  GEOSPAR_H5(H5Pget_link_creation_order(creation.get(), &order_flags));
  const H5_index_t index = (order_flags & H5P_CRT_ORDER_INDEXED) != 0 ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  std::vector<std::string> names;
  names.reserve(info.nlinks);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t length = GEOSPAR_H5(H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT));
    std::vector<char> name(static_cast<std::size_t>(length) + 1, '\0');
    GEOSPAR_H5(H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT));
    names.emplace_back(name.data());
  }
  return names;
}

std::vector<std::string> attribute_names(hid_t object) {
  struct Collect {
    static herr_t name(hid_t, const char* attribute, const H5A_info_t*, void* names) {
      static_cast<std::vector<std::string>*>(names)->emplace_back(attribute);
      return 0;
    }
  };
  std::vector<std::string> names;
  GEOSPAR_H5(H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, nullptr, &Collect::name, &names));
  return names;
}

// A scalar attribute as text: a fixed-length string as is, an integer in decimal, a real with
// 17 significant digits (so equal text means equal value).
std::string attribute_text(hid_t object, const std::string& name, const std::string& where) {
  H5Id attribute{GEOSPAR_H5(H5Aopen(object, name.c_str(), H5P_DEFAULT)), H5Aclose};
  H5Id type{GEOSPAR_H5(H5Aget_type(attribute.get())), H5Tclose};
  H5Id space{GEOSPAR_H5(H5Aget_space(attribute.get())), H5Sclose};
  const H5T_class_t type_class = GEOSPAR_H5(H5Tget_class(type.get()));
  const bool scalar = GEOSPAR_H5(H5Sget_simple_extent_npoints(space.get())) == 1;
  if (scalar && type_class == H5T_STRING && GEOSPAR_H5(H5Tis_variable_str(type.get())) == 0) {
    std::vector<char> text(H5Tget_size(type.get()) + 1, '\0');
    GEOSPAR_H5(H5Aread(attribute.get(), type.get(), text.data()));
    return text.data();
  }
  if (scalar && type_class == H5T_INTEGER) {
    std::int64_t value = 0;
    GEOSPAR_H5(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value));
    return std::to_string(value);
  }
  if (scalar && type_class == H5T_FLOAT) {
    double value = 0.0;
    GEOSPAR_H5(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value));
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return text;
  }
  throw std::runtime_error("attribute '" + name + "' of " + where +
                           " is not a scalar fixed-length string, integer or real, which geospar diff reads");
}

// Scalar attribute `name` of `object` read as `memory_type` (H5T_NATIVE_INT64 or _DOUBLE).
template <class T>
T numeric_attribute(hid_t object, const char* name, hid_t memory_type, const std::string& where) {
  if (GEOSPAR_H5(H5Aexists(object, name)) == 0) {
    throw std::runtime_error(where + " has no attribute '" + name + "'");
  }
  H5Id attribute{GEOSPAR_H5(H5Aopen(object, name, H5P_DEFAULT)), H5Aclose};
  T value{};
  GEOSPAR_H5(H5Aread(attribute.get(), memory_type, &value));
  return value;
}

// One dataset read whole: (rows) or (rows, components), reals as double, integers as int64.
struct Column {
  bool integer = false;
  hsize_t rows = 0;
  hsize_t components = 1;
  std::vector<double> real;
  std::vector<std::int64_t> whole;
};

Column read_column(hid_t group, const std::string& name, const std::string& where) {
  H5Id dataset{GEOSPAR_H5(H5Dopen2(group, name.c_str(), H5P_DEFAULT)), H5Dclose};
  H5Id space{GEOSPAR_H5(H5Dget_space(dataset.get())), H5Sclose};
  H5Id type{GEOSPAR_H5(H5Dget_type(dataset.get())), H5Tclose};
  const int dims = GEOSPAR_H5(H5Sget_simple_extent_ndims(space.get()));
  const H5T_class_t type_class = GEOSPAR_H5(H5Tget_class(type.get()));
  if ((dims != 1 && dims != 2) || (type_class != H5T_FLOAT && type_class != H5T_INTEGER)) {
    throw std::runtime_error(where + " is not a 1-D or 2-D dataset of reals or integers");
  }
  std::array<hsize_t, 2> shape{0, 1};
  GEOSPAR_H5(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr));
  Column column;
  column.integer = type_class == H5T_INTEGER;
  column.rows = shape[0];
  column.components = shape[1];
  const std::size_t count = column.rows * column.components;
  if (column.integer) {
    column.whole.resize(count);
    if (count > 0) {
      GEOSPAR_H5(H5Dread(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, column.whole.data()));
    }
  } else {
    column.real.resize(count);
    if (count > 0) {
      GEOSPAR_H5(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, column.real.data()));
    }
  }
  return column;
}

// ---- values --------------------------------------------------------------------------

struct Difference {
  bool differs = false;  // not bitwise (reals) or numerically (integers) equal
  double abs = 0.0;      // |a − b|; +inf when exactly one is NaN or the NaNs differ
};

Difference difference(double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return {};
  if (std::isnan(a) || std::isnan(b)) return {true, std::numeric_limits<double>::infinity()};
  return {true, std::fabs(a - b)};  // inf against −inf or a finite value: inf
}

Difference difference(std::int64_t a, std::int64_t b) {
  if (a == b) return {};
  const std::uint64_t gap = a > b ? static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b)
                                  : static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a);
  return {true, static_cast<double>(gap)};
}

// Accumulates the differences of one item into its DiffEntry. A value is beyond tol when it
// differs and tol is 0, or when its difference exceeds tol.
class Tally {
 public:
  Tally(DiffEntry& entry, double tol) : entry_(entry), tol_(tol) {}

  template <class T>
  void add(T a, T b, std::int64_t where) {
    const Difference d = difference(a, b);
    ++entry_.values;
    if (!d.differs) return;
    if (tol_ == 0.0 || d.abs > tol_) ++entry_.beyond_tol;
    if (!entry_.at || d.abs > entry_.max_abs_diff) entry_.at = where;
    entry_.max_abs_diff = std::max(entry_.max_abs_diff, d.abs);
  }

 private:
  DiffEntry& entry_;
  double tol_;
};

// Row i of `a` against row b_row[i] of `b`, every component, labelled label[i].
template <class T>
void tally_rows(const std::vector<T>& a, const std::vector<T>& b, std::size_t components,
                const std::vector<std::size_t>& b_row, const std::vector<std::int64_t>& label, Tally& tally) {
  for (std::size_t i = 0; i < b_row.size(); ++i) {
    for (std::size_t k = 0; k < components; ++k) {
      tally.add(a[i * components + k], b[b_row[i] * components + k], label[i]);
    }
  }
}

// ---- the comparison ------------------------------------------------------------------

std::string child(const std::string& parent, const std::string& name) {
  std::string path = parent;
  path += '/';
  path += name;
  return path;
}

// Both files open, their names for messages, and the report being filled.
class Comparison {
 public:
  Comparison(const std::string& a, const std::string& b, double tol)
      : name_{a, b}, file_{open_read_only(a), open_read_only(b)} {
    report_.tol = tol;
  }

  DiffReport run() {
    H5Id root_a = open_group(file_[0].get(), "/");
    H5Id root_b = open_group(file_[1].get(), "/");
    compare_root_attributes(root_a.get(), root_b.get());
    const auto compared = [](std::vector<std::string> names) {
      std::erase_if(names, [](const std::string& name) {
        return std::find(derived_groups.begin(), derived_groups.end(), name) != derived_groups.end();
      });
      return names;
    };
    const std::vector<std::string> groups =
        same_names(compared(link_names(root_a.get())), compared(link_names(root_b.get())), "group /");
    if (std::find(groups.begin(), groups.end(), "timeseries") != groups.end()) compare_timeseries();
    if (std::find(groups.begin(), groups.end(), "snapshots") != groups.end()) compare_snapshots();
    return std::move(report_);
  }

 private:
  [[noreturn]] void differ(const std::string& sentence) const {
    throw std::runtime_error(name_[0] + " and " + name_[1] + " differ in structure: " + sentence);
  }

  // Returns `a`, after checking that `b` holds the same names in any order (names of links
  // or attributes of one object never repeat); `what` prefixes a name in the message.
  std::vector<std::string> same_names(std::vector<std::string> a, const std::vector<std::string>& b,
                                      const std::string& what) const {
    for (int side = 0; side < 2; ++side) {
      const std::vector<std::string>& here = side == 0 ? a : b;
      const std::vector<std::string>& there = side == 0 ? b : a;
      for (const std::string& name : here) {
        if (std::find(there.begin(), there.end(), name) == there.end()) {
          differ(what + name + " is in " + name_[side] + " but not in " + name_[1 - side]);
        }
      }
    }
    return a;
  }

  void compare_root_attributes(hid_t root_a, hid_t root_b) const {
    const auto compared = [](std::vector<std::string> names) {
      std::erase_if(names, [](const std::string& name) {
        return std::find(run_specific_attributes.begin(), run_specific_attributes.end(), name) !=
               run_specific_attributes.end();
      });
      return names;
    };
    for (const std::string& name :
         same_names(compared(attribute_names(root_a)), compared(attribute_names(root_b)), "root attribute ")) {
      const std::string text_a = attribute_text(root_a, name, name_[0]);
      const std::string text_b = attribute_text(root_b, name, name_[1]);
      if (text_a != text_b) attribute_differs(name, text_a, text_b);
    }
  }

  [[noreturn]] void attribute_differs(const std::string& name, const std::string& text_a,
                                      const std::string& text_b) const {
    differ("root attribute " + name + " is '" + text_a + "' in " + name_[0] + " and '" + text_b + "' in " + name_[1]);
  }

  void compare_timeseries() {
    H5Id group_a = open_group(file_[0].get(), "/timeseries");
    H5Id group_b = open_group(file_[1].get(), "/timeseries");
    for (const std::string& name :
         same_names(link_names(group_a.get()), link_names(group_b.get()), "dataset /timeseries/")) {
      const std::string path = "/timeseries/" + name;
      const Column a = read_column(group_a.get(), name, path + " in " + name_[0]);
      const Column b = read_column(group_b.get(), name, path + " in " + name_[1]);
      same_shape(a, b, path);
      std::vector<std::size_t> rows(a.rows);
      std::vector<std::int64_t> labels(a.rows);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        rows[i] = i;
        labels[i] = static_cast<std::int64_t>(i);
      }
      tally_column(path, DiffItem::timeseries_column, a, b, rows, labels);
    }
  }

  void compare_snapshots() {
    H5Id group_a = open_group(file_[0].get(), "/snapshots");
    H5Id group_b = open_group(file_[1].get(), "/snapshots");
    for (const std::string& entity :
         same_names(link_names(group_a.get()), link_names(group_b.get()), "entity /snapshots/")) {
      const std::string path = "/snapshots/" + entity;
      H5Id entity_a = open_group(group_a.get(), entity);
      H5Id entity_b = open_group(group_b.get(), entity);
      std::vector<std::string> index_a = link_names(entity_a.get());
      const std::vector<std::string> index_b = link_names(entity_b.get());
      if (index_a.size() != index_b.size()) {
        differ(path + " holds " + std::to_string(index_a.size()) + " snapshots in " + name_[0] + " and " +
               std::to_string(index_b.size()) + " in " + name_[1]);
      }
      index_a = same_names(std::move(index_a), index_b, "snapshot " + path + "/");
      std::sort(index_a.begin(), index_a.end());  // zero-padded indices: time order
      for (const std::string& index : index_a) compare_snapshot(child(path, index));
    }
  }

  void compare_snapshot(const std::string& path) {
    H5Id group_a = open_group(file_[0].get(), path);
    H5Id group_b = open_group(file_[1].get(), path);
    compare_step_and_time(group_a.get(), group_b.get(), path);
    const std::vector<std::string> columns =
        same_names(link_names(group_a.get()), link_names(group_b.get()), "dataset " + path + "/");
    if (std::find(columns.begin(), columns.end(), "gid") == columns.end()) {
      differ("snapshot " + path + " has no gid column, so its rows cannot be matched");
    }
    const Column gid_a = read_column(group_a.get(), "gid", path + "/gid in " + name_[0]);
    const Column gid_b = read_column(group_b.get(), "gid", path + "/gid in " + name_[1]);
    const std::vector<std::size_t> b_row = match_gids(gid_a, gid_b, path);
    for (const std::string& name : columns) {
      const std::string column_path = child(path, name);
      const Column a = read_column(group_a.get(), name, column_path + " in " + name_[0]);
      const Column b = read_column(group_b.get(), name, column_path + " in " + name_[1]);
      same_shape(a, b, column_path);
      if (a.rows != gid_a.rows) {
        differ(column_path + " has " + std::to_string(a.rows) + " rows but the snapshot has " +
               std::to_string(gid_a.rows) + " gids");
      }
      tally_column(column_path, DiffItem::snapshot_column, a, b, b_row, gid_a.whole);
    }
  }

  // The step must be equal; the time is a compared value (entry "<path>@time").
  void compare_step_and_time(hid_t group_a, hid_t group_b, const std::string& path) {
    const std::string where_a = path + " in " + name_[0];
    const std::string where_b = path + " in " + name_[1];
    const auto step_a = numeric_attribute<std::int64_t>(group_a, "step", H5T_NATIVE_INT64, where_a);
    const auto step_b = numeric_attribute<std::int64_t>(group_b, "step", H5T_NATIVE_INT64, where_b);
    if (step_a != step_b) {
      differ("snapshot " + path + " is at step " + std::to_string(step_a) + " in " + name_[0] + " and step " +
             std::to_string(step_b) + " in " + name_[1]);
    }
    DiffEntry& time = add_entry(path + "@time", DiffItem::attribute);
    Tally(time, report_.tol)
        .add(numeric_attribute<double>(group_a, "time", H5T_NATIVE_DOUBLE, where_a),
             numeric_attribute<double>(group_b, "time", H5T_NATIVE_DOUBLE, where_b), 0);
    time.at.reset();  // an attribute has no location
  }

  // b_row[i]: the row of `b` holding the gid of row i of `a`. The gid sets must be equal.
  std::vector<std::size_t> match_gids(const Column& a, const Column& b, const std::string& path) const {
    for (int side = 0; side < 2; ++side) {
      const Column& gid = side == 0 ? a : b;
      if (!gid.integer || gid.components != 1) {
        differ(path + "/gid in " + name_[side] + " is not a column of integers");
      }
    }
    if (a.rows != b.rows) {
      differ("snapshot " + path + " has " + std::to_string(a.rows) + " rows in " + name_[0] + " and " +
             std::to_string(b.rows) + " in " + name_[1]);
    }
    std::unordered_map<std::int64_t, std::size_t> row_of;
    row_of.reserve(b.whole.size());
    for (std::size_t j = 0; j < b.whole.size(); ++j) {
      if (!row_of.emplace(b.whole[j], j).second) repeated_gid(b.whole[j], path, 1);
    }
    std::vector<std::size_t> b_row(a.whole.size());
    std::vector<bool> matched(b.whole.size(), false);
    for (std::size_t i = 0; i < a.whole.size(); ++i) {
      const auto found = row_of.find(a.whole[i]);
      if (found == row_of.end()) {
        differ("gid " + std::to_string(a.whole[i]) + " is in snapshot " + path + " of " + name_[0] + " but not of " +
               name_[1]);
      }
      if (matched[found->second]) repeated_gid(a.whole[i], path, 0);
      matched[found->second] = true;
      b_row[i] = found->second;
    }
    return b_row;  // as many rows, no repeat on either side, a ⊆ b: the sets are equal
  }

  [[noreturn]] void repeated_gid(std::int64_t gid, const std::string& path, int side) const {
    differ("gid " + std::to_string(gid) + " appears twice in snapshot " + path + " of " + name_[side]);
  }

  void same_shape(const Column& a, const Column& b, const std::string& path) const {
    if (a.integer != b.integer) {
      differ(path + " holds " + (a.integer ? "integers" : "reals") + " in " + name_[0] + " and " +
             (b.integer ? "integers" : "reals") + " in " + name_[1]);
    }
    if (a.components != b.components) {
      differ(path + " has " + std::to_string(a.components) + " components in " + name_[0] + " and " +
             std::to_string(b.components) + " in " + name_[1]);
    }
    if (a.rows != b.rows) {
      differ(path + " has " + std::to_string(a.rows) + " rows in " + name_[0] + " and " + std::to_string(b.rows) +
             " in " + name_[1]);
    }
  }

  void tally_column(const std::string& path, DiffItem item, const Column& a, const Column& b,
                    const std::vector<std::size_t>& b_row, const std::vector<std::int64_t>& labels) {
    Tally tally(add_entry(path, item), report_.tol);
    if (a.integer) {
      tally_rows(a.whole, b.whole, a.components, b_row, labels, tally);
    } else {
      tally_rows(a.real, b.real, a.components, b_row, labels, tally);
    }
  }

  DiffEntry& add_entry(const std::string& path, DiffItem item) {
    DiffEntry& entry = report_.entries.emplace_back();
    entry.path = path;
    entry.item = item;
    return entry;
  }

  std::array<std::string, 2> name_;  // the paths as given, for messages
  std::array<H5Id, 2> file_;
  DiffReport report_;
};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

std::size_t DiffReport::datasets() const {
  return static_cast<std::size_t>(std::count_if(
      entries.begin(), entries.end(), [](const DiffEntry& entry) { return entry.item != DiffItem::attribute; }));
}

double DiffReport::max_abs_diff() const {
  double largest = 0.0;
  for (const DiffEntry& entry : entries) largest = std::max(largest, entry.max_abs_diff);
  return largest;
}

bool DiffReport::within_tol() const {
  return std::all_of(entries.begin(), entries.end(), [](const DiffEntry& entry) { return entry.within_tol(); });
}

DiffReport diff_outputs(const std::string& a, const std::string& b, double tol) {
  if (!(tol >= 0.0)) throw std::invalid_argument("diff tolerance " + number(tol) + " is not a number >= 0");
  return Comparison(a, b, tol).run();
}

std::string format_entry(const DiffEntry& entry) {
  std::string line = entry.path + " max_abs_diff=" + number(entry.max_abs_diff);
  if (entry.item != DiffItem::attribute) {
    line += entry.item == DiffItem::snapshot_column ? " gid=" : " row=";
    line += entry.at ? std::to_string(*entry.at) : "-";
  }
  return line + " beyond_tol=" + std::to_string(entry.beyond_tol) + "/" + std::to_string(entry.values);
}

std::string format_summary(const DiffReport& report) {
  return "diff: datasets=" + std::to_string(report.datasets()) + " max_abs_diff=" + number(report.max_abs_diff()) +
         " within_tol=" + (report.within_tol() ? "yes" : "no");
}

}  // namespace geospar::io
