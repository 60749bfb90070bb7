// A study's case records and its table (study_table.hpp).
#include "drivers/study_table.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "core/storage/byte_archive.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/output/exact_number.hpp"
#include "io/output/h5_attributes.hpp"
#include "io/output/h5_check.hpp"

namespace geospar::drivers {

namespace fs = std::filesystem;

namespace {

constexpr const char* case_record_format = "geospar study case";
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Every field of an outcome, in one order (write_case_record, read_case_record).
template <class Outcome, class Visit>
void visit_outcome(Outcome& o, Visit&& visit) {
  visit(o.status);
  visit(o.message);
  visit(o.result.t_peak);
  visit(o.result.u_at_t_peak);
  visit(o.result.t_max);
  visit(o.result.u_at_t_max);
  visit(o.result.peak_passed);
  visit(o.result.pulled);
  visit(o.result.head_displacement);
  visit(o.result.analytic);
  visit(o.result.analytic_runout);
  visit(o.result.analytic_legs);
  visit(o.result.analytic_with_bend_gain);
  visit(o.result.steps);
  visit(o.result.upper_face_resistance);
  visit(o.result.lower_face_resistance);
  visit(o.result.lip_ratio);
  visit(o.result.near_leg_pressure);
  visit(o.result.far_leg_pressure);
  visit(o.result.front_wall_on_cover);
  visit(o.result.components_sum);
  visit(o.result.restated);
  visit(o.wall_s);
}

// One dataset of a snapshot group, as doubles (row-major), or empty when absent.
std::vector<double> read_doubles(hid_t file, const std::string& path) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return {};
  const io::H5Id set{H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (!set.valid()) return {};
  const io::H5Id space{H5Dget_space(set.get()), H5Sclose};
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  std::vector<double> values(n);
  const bool read = n == 0 || H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0;
  return read ? values : std::vector<double>{};
}

// The snapshot groups' names of an entity, in order.
std::vector<std::string> snapshot_names(hid_t file, const std::string& entity) {
  std::vector<std::string> names;
  const std::string path = "/snapshots/" + entity;
  if (H5Lexists(file, "/snapshots", H5P_DEFAULT) <= 0 || H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return names;
  const io::H5Id group{H5Gopen2(file, path.c_str(), H5P_DEFAULT), H5Gclose};
  if (!group.valid()) return names;
  H5G_info_t info{};
  H5Gget_info(group.get(), &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[64];
    if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) > 0)
      names.emplace_back(name);
  }
  return names;
}

// Body id → the mean of its discs' positions, in one disc snapshot.
std::map<std::int64_t, std::pair<double, double>> centroids(hid_t file, const std::string& group) {
  const std::vector<double> position = read_doubles(file, group + "/position");
  const std::vector<double> body = read_doubles(file, group + "/body");
  std::map<std::int64_t, std::pair<double, double>> sum;
  std::map<std::int64_t, int> count;
  if (position.size() != 2 * body.size()) return {};
  for (std::size_t d = 0; d < body.size(); ++d) {
    const auto b = static_cast<std::int64_t>(body[d]);
    sum[b].first += position[2 * d];
    sum[b].second += position[2 * d + 1];
    ++count[b];
  }
  for (auto& [b, c] : sum) {
    c.first /= count[b];
    c.second /= count[b];
  }
  return sum;
}

// The soil's displacement ratio of a pull-out's output (io/scripts/plot_pullout.py's
// zone_ratio): the mean displacement, from the first disc snapshot to the last, of the
// bodies whose centroid starts in the anchoring zone (the root's pullout.zone_*), over
// the head's displacement `u`. NaN when it cannot be measured.
double soil_displacement_ratio(const fs::path& output, double u) {
  if (!(u > 0.0) || !fs::exists(output)) return nan;
  const io::H5Id owned{H5Fopen(output.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (!owned.valid()) return nan;
  const hid_t file = owned.get();
  double ratio = nan;
  try {
    const std::vector<std::string> snaps = snapshot_names(file, "discs");
    double zone[4] = {};
    const char* corners[4] = {"pullout.zone_x0", "pullout.zone_x1", "pullout.zone_y0", "pullout.zone_y1"};
    for (int k = 0; k < 4; ++k) zone[k] = std::stod(io::read_string_attribute(file, corners[k]));
    if (snaps.size() >= 2) {
      const auto first = centroids(file, "/snapshots/discs/" + snaps.front());
      const auto last = centroids(file, "/snapshots/discs/" + snaps.back());
      double moved = 0.0;
      int bodies = 0;
      for (const auto& [b, start] : first) {
        const auto end = last.find(b);
        if (end == last.end() || start.first < zone[0] || start.first > zone[1] || start.second < zone[2] ||
            start.second > zone[3])
          continue;
        moved += std::hypot(end->second.first - start.first, end->second.second - start.second);
        ++bodies;
      }
      if (bodies > 0) ratio = moved / bodies / u;
    }
  } catch (const std::exception&) {  // not a pull-out's output (no zone attributes)
    ratio = nan;
  }
  return ratio;
}

std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

std::string number_text(double v) { return std::isfinite(v) ? io::exact_number(v) : std::string(); }

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", s);
  return text;
}

void write_doubles(hid_t file, const std::string& name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  const io::H5Id space{io::h5_check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"), H5Sclose};
  io::H5Id set{
      io::h5_check(H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "H5Dcreate2"),
      H5Dclose};
  if (n > 0)
    io::h5_check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dwrite");
  set.close("H5Dclose");
}

}  // namespace

const char* status_word(int status) {
  if (status == 0) return "done";
  if (status == 75) return "interrupted";
  return "failed";
}

fs::path case_record_path(const fs::path& folder, const io::StudyCase& c) { return folder / (c.name() + ".result.h5"); }

void write_case_record(const io::StudySpec& spec, const io::StudyCase& c, const fs::path& folder,
                       const CaseOutcome& outcome) {
  core::ByteWriter out;
  visit_outcome(outcome, [&out](const auto& field) { out.put(field); });
  io::write_record(case_record_path(folder, c).string(), case_record_format, spec.resolved, out.bytes());
}

std::optional<CaseOutcome> read_case_record(const io::StudySpec& spec, const io::StudyCase& c, const fs::path& folder) {
  const fs::path path = case_record_path(folder, c);
  if (!fs::exists(path)) return std::nullopt;
  try {
    const io::Record record = io::read_record(path.string(), case_record_format);
    if (record.resolved_deck != spec.resolved) return std::nullopt;
    CaseOutcome outcome;
    core::ByteReader in(record.bytes, path.string());
    visit_outcome(outcome, [&in](auto& field) { in.get(field); });
    in.expect_end();
    return outcome;
  } catch (const std::exception&) {  // damaged: the case runs again
    return std::nullopt;
  }
}

int write_study_table(const io::StudySpec& spec, const fs::path& folder) {
  struct Row {
    const io::StudyCase* c;
    std::optional<CaseOutcome> outcome;
    double ratio = nan;
  };
  std::vector<Row> rows;
  int done = 0;
  for (const io::StudyCase& c : spec.cases) {
    Row row{&c, read_case_record(spec, c, folder)};
    if (row.outcome && row.outcome->status == 0) {
      ++done;
      if (spec.base_kind == "pullout")
        row.ratio = soil_displacement_ratio(folder / (c.name() + ".h5"), row.outcome->result.head_displacement);
    }
    rows.push_back(std::move(row));
  }
  // ---- study.csv ----
  std::ofstream csv(folder / "study.csv");
  csv << "case";
  for (const std::string& key : spec.keys) csv << ',' << csv_text(key);
  csv << ",seed,status,T_peak_kN_per_m,head_displacement_at_T_peak_m,T_max_kN_per_m,head_displacement_at_T_max_m,"
         "analytic_kN_per_m,analytic_runout_kN_per_m,analytic_legs_kN_per_m,analytic_with_bend_gain_kN_per_m,"
         "upper_face_resistance_kN_per_m,lower_face_resistance_kN_per_m,lip_ratio,near_leg_K,far_leg_K,"
         "front_wall_on_cover_kN_per_m,components_sum_kN_per_m,restated_kN_per_m,soil_displacement_ratio,pull_end,"
         "pulled_m,steps,wall_s,output,message\n";
  const bool pullout = spec.base_kind == "pullout";
  const auto kN = [](double v) { return v / 1e3; };
  for (const Row& r : rows) {
    csv << r.c->name();
    for (const io::StudyValue& v : r.c->values) csv << ',' << csv_text(v.text);
    csv << ',' << (r.c->seed ? std::to_string(*r.c->seed) : std::string());
    if (!r.outcome) {
      csv << ",not run,,,,,,,,,,,,,,,,,,,,,," << csv_text(r.c->name() + ".h5") << ",\n";
      continue;
    }
    const CaseOutcome& o = *r.outcome;
    const PulloutResult& p = o.result;
    const bool values = pullout && o.status == 0;
    csv << ',' << status_word(o.status);
    for (const double v :
         {kN(p.t_peak), p.u_at_t_peak, kN(p.t_max), p.u_at_t_max, kN(p.analytic), kN(p.analytic_runout),
          kN(p.analytic_legs), kN(p.analytic_with_bend_gain), kN(p.upper_face_resistance), kN(p.lower_face_resistance),
          p.lip_ratio, p.near_leg_pressure, p.far_leg_pressure, kN(p.front_wall_on_cover), kN(p.components_sum),
          kN(p.restated), r.ratio})
      csv << ',' << (values ? number_text(v) : std::string());
    csv << ',' << (values ? pull_end_word(p.peak_passed) : "") << ','
        << (values ? number_text(p.pulled) : std::string());
    csv << ',' << (o.status == 0 ? std::to_string(p.steps) : std::string()) << ',' << seconds_text(o.wall_s) << ','
        << csv_text(r.c->name() + ".h5") << ',' << csv_text(o.message) << '\n';
  }
  csv.close();
  // ---- study.h5: the numeric columns, the case outputs linked ----
  const fs::path h5 = folder / "study.h5";
  io::H5Id owned{io::h5_check(H5Fcreate(h5.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "H5Fcreate"), H5Fclose};
  const hid_t file = owned.get();
  io::write_string_attribute(file, "format", "geospar study");
  io::write_string_attribute(file, "deck_resolved", spec.resolved);
  io::write_string_attribute(file, "base_kind", spec.base_kind);
  std::string keys;
  for (const std::string& key : spec.keys) keys += (keys.empty() ? "" : ",") + key;
  io::write_string_attribute(file, "varied_keys", keys);
  const auto column = [&](const std::string& name, auto value) {
    std::vector<double> v;
    for (const Row& r : rows) v.push_back(value(r));
    write_doubles(file, name, v);
  };
  const auto ok = [pullout](const Row& r) { return pullout && r.outcome && r.outcome->status == 0; };
  for (std::size_t k = 0; k < spec.keys.size(); ++k)
    column("vary:" + spec.keys[k], [k](const Row& r) { return r.c->values[k].number; });
  column("seed", [](const Row& r) { return r.c->seed ? static_cast<double>(*r.c->seed) : nan; });
  column("status", [](const Row& r) { return r.outcome ? static_cast<double>(r.outcome->status) : nan; });
  column("T_peak_N_per_m", [&](const Row& r) { return ok(r) ? r.outcome->result.t_peak : nan; });
  column("head_displacement_at_T_peak_m", [&](const Row& r) { return ok(r) ? r.outcome->result.u_at_t_peak : nan; });
  column("T_max_N_per_m", [&](const Row& r) { return ok(r) ? r.outcome->result.t_max : nan; });
  column("head_displacement_at_T_max_m", [&](const Row& r) { return ok(r) ? r.outcome->result.u_at_t_max : nan; });
  column("analytic_N_per_m", [&](const Row& r) { return ok(r) ? r.outcome->result.analytic : nan; });
  column("analytic_with_bend_gain_N_per_m",
         [&](const Row& r) { return ok(r) ? r.outcome->result.analytic_with_bend_gain : nan; });
  const auto result_column = [&](const std::string& name, double PulloutResult::*field) {
    column(name, [&, field](const Row& r) { return ok(r) ? r.outcome->result.*field : nan; });
  };
  result_column("upper_face_resistance_N_per_m", &PulloutResult::upper_face_resistance);
  result_column("lower_face_resistance_N_per_m", &PulloutResult::lower_face_resistance);
  result_column("lip_ratio", &PulloutResult::lip_ratio);
  result_column("near_leg_K", &PulloutResult::near_leg_pressure);
  result_column("far_leg_K", &PulloutResult::far_leg_pressure);
  result_column("front_wall_on_cover_N_per_m", &PulloutResult::front_wall_on_cover);
  result_column("components_sum_N_per_m", &PulloutResult::components_sum);
  result_column("restated_N_per_m", &PulloutResult::restated);
  column("soil_displacement_ratio", [](const Row& r) { return r.ratio; });
  column("peak_passed", [&](const Row& r) { return ok(r) ? (r.outcome->result.peak_passed ? 1.0 : 0.0) : nan; });
  column("pulled_m", [&](const Row& r) { return ok(r) ? r.outcome->result.pulled : nan; });
  column("wall_s", [](const Row& r) { return r.outcome ? r.outcome->wall_s : nan; });
  io::H5Id cases{io::h5_check(H5Gcreate2(file, "cases", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2(/cases)"),
                 H5Gclose};
  for (const Row& r : rows)
    io::h5_check(H5Lcreate_external((r.c->name() + ".h5").c_str(), "/", cases.get(), r.c->name().c_str(), H5P_DEFAULT,
                                    H5P_DEFAULT),
                 "H5Lcreate_external");
  cases.close("H5Gclose(/cases)");
  owned.close("H5Fclose(study.h5)");
  return done;
}

}  // namespace geospar::drivers
