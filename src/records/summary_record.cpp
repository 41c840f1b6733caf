#include "records/summary_record.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/json_read.hpp"

namespace greenpack {

namespace {

// the point's fields by name: every one is a column of summary.csv and a key of summary.json
struct NumberField {
  const char* name;
  double SummaryPoint::*member;
  bool count = false;        // written as an integer
  bool added_later = false;  // added within schema 1: absent from older summaries (read as NaN)
};
struct FlagField {
  const char* name;
  std::optional<bool> SummaryPoint::*member;
  bool added_later = false;  // absent from older summaries (read as no value)
};
constexpr NumberField number_fields[] = {
    {"friction", &SummaryPoint::friction}, {"force_target", &SummaryPoint::force_target},
    {"apparent_force", &SummaryPoint::apparent_force}, {"mu_over_force", &SummaryPoint::mu_over_force, false, true},
    {"swelling", &SummaryPoint::swelling},
    {"xi_mu", &SummaryPoint::xi_mu}, {"xi_mu_over_L", &SummaryPoint::xi_mu_over_L}, {"xi_half", &SummaryPoint::xi_half},
    {"xi_cross", &SummaryPoint::xi_cross}, {"theta_mu", &SummaryPoint::theta_mu}, {"theta_first", &SummaryPoint::theta_first},
    {"ell_mu", &SummaryPoint::ell_mu}, {"fwhm_ratio", &SummaryPoint::fwhm_ratio}, {"slid_contacts", &SummaryPoint::slid_contacts, true},
    {"opened_contacts", &SummaryPoint::opened_contacts, true}, {"closed_contacts", &SummaryPoint::closed_contacts, true},
    {"R_s", &SummaryPoint::R_s}, {"R_s50", &SummaryPoint::R_s50}, {"dilatation_l2", &SummaryPoint::dilatation_l2},
    {"full_shell_radial_force", &SummaryPoint::full_shell_radial_force}, {"particles", &SummaryPoint::particles},
    {"box_length", &SummaryPoint::box_length, false, true},
    {"relaxations", &SummaryPoint::relaxations, true}, {"wall_s", &SummaryPoint::wall_s}};
constexpr FlagField flag_fields[] = {{"spans_domain", &SummaryPoint::spans_domain},
                                     {"box_limited", &SummaryPoint::box_limited},
                                     {"xi_half_box_limited", &SummaryPoint::xi_half_box_limited},
                                     {"xi_cross_box_limited", &SummaryPoint::xi_cross_box_limited},
                                     {"theta_box_limited", &SummaryPoint::theta_box_limited, true},
                                     {"R_s_box_limited", &SummaryPoint::R_s_box_limited, true},
                                     {"xi_estimators_disagree", &SummaryPoint::xi_estimators_disagree},
                                     {"in_collapse_window", &SummaryPoint::in_collapse_window, true}};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

double SummaryPoint::column(const std::string& name) const {
  const SummaryPoint& p = *this;
  if (name == "converged") return p.converged ? 1 : 0;
  if (name == "calibrated") return p.calibrated ? 1 : 0;
  if (name == "twin_peak") return p.response ? (p.twin_peak() ? 1 : 0) : NAN;
  for (const auto& f : number_fields)
    if (name == f.name) return p.*f.member;
  for (const auto& f : flag_fields)
    if (name == f.name) return p.*f.member ? (*(p.*f.member) ? 1 : 0) : NAN;
  throw Error("summary: no column " + name);
}

namespace {

std::map<std::string, FitRecord> fits_of(const JsonReader& r, const std::vector<std::string>& keys) {
  std::map<std::string, FitRecord> out;
  for (const auto& k : keys)
    if (r.json().contains(k)) out[k] = FitRecord::from_json(r.json()[k], "fit \"" + k + "\"");
  return out;
}

}  // namespace

FitRecord FitRecord::from_json(const nlohmann::json& j, const std::string& where) {
  const JsonReader r(j, where);
  FitRecord f;
  f.valid = r.flag("valid");
  f.points = int(r.integer("points"));
  if (f.points > 0) f.mu_lo = r.number("mu_lo"), f.mu_hi = r.number("mu_hi");
  if (!f.valid) {
    f.reason = r.text("reason");
    return f;
  }
  f.exponent = r.number("exponent");
  f.exponent_error = r.number("exponent_error");
  f.bootstrap_error = r.number("bootstrap_error");
  f.bootstrap_resamples = int(r.integer("bootstrap_resamples"));
  f.prefactor = r.number("prefactor");
  f.r_squared = r.number("r_squared");
  if (j.contains("force_exponent")) {
    f.joint = true;
    f.force_exponent = r.number("force_exponent");
    f.force_exponent_error = r.number("force_exponent_error");
    f.force_exponent_bootstrap_error = r.number("force_exponent_bootstrap_error");
  }
  return f;
}

nlohmann::json FitRecord::to_json() const {
  nlohmann::json j = {{"valid", valid}, {"points", points}};
  if (points > 0) j["mu_lo"] = mu_lo, j["mu_hi"] = mu_hi;
  if (!valid) {
    j["reason"] = reason;
    return j;
  }
  j.update({{"exponent", exponent}, {"exponent_error", exponent_error}, {"bootstrap_error", bootstrap_error},
            {"bootstrap_resamples", bootstrap_resamples}, {"prefactor", prefactor}, {"r_squared", r_squared}});
  if (joint)
    j.update({{"force_exponent", force_exponent}, {"force_exponent_error", force_exponent_error},
              {"force_exponent_bootstrap_error", force_exponent_bootstrap_error}});
  return j;
}

HeadlineRecord HeadlineRecord::from_json(const nlohmann::json& j, const std::string& where) {
  const JsonReader r(j, where);
  HeadlineRecord h;
  h.estimator = r.text("estimator");
  h.fit = FitRecord::from_json(r.object("fit").json(), where + ": fit");
  for (const auto& [k, v] : r.object("systematics").json().items()) h.systematics[k] = FitRecord::from_json(v, where + ": systematics." + k);
  for (const auto& [k, v] : r.object("beside").json().items()) h.beside[k] = FitRecord::from_json(v, where + ": beside." + k);
  h.spread = r.number_or_null("spread").value_or(NAN);
  h.particles_lo = r.number("particles_lo");
  h.particles_hi = r.number("particles_hi");
  return h;
}

nlohmann::json HeadlineRecord::to_json() const {
  nlohmann::json j = {{"estimator", estimator}, {"fit", fit.to_json()}, {"systematics", nlohmann::json::object()}, {"beside", nlohmann::json::object()},
                      {"spread", number_or_null(spread)}, {"particles_lo", particles_lo}, {"particles_hi", particles_hi}};
  for (const auto& [k, f] : systematics) j["systematics"][k] = f.to_json();
  for (const auto& [k, f] : beside) j["beside"][k] = f.to_json();
  return j;
}

const std::vector<std::string>& SweepSummary::csv_names() {
  static const std::vector<std::string> names = {
      "friction", "force_target", "apparent_force", "mu_over_force", "in_collapse_window", "swelling", "converged", "calibrated", "twin_peak", "xi_mu", "xi_mu_over_L",
      "spans_domain", "box_limited", "xi_half", "xi_half_box_limited", "xi_cross", "xi_cross_box_limited",
      "xi_estimators_disagree", "theta_mu", "theta_first", "theta_box_limited", "ell_mu", "fwhm_ratio", "slid_contacts", "opened_contacts",
      "closed_contacts", "R_s", "R_s50", "R_s_box_limited", "dilatation_l2", "full_shell_radial_force", "particles", "box_length", "relaxations", "wall_s"};
  return names;
}

std::vector<std::vector<double>> SweepSummary::csv_values() const {
  std::vector<std::vector<double>> cols;
  for (const auto& n : csv_names()) {
    cols.emplace_back();
    for (const auto& p : points) cols.back().push_back(p.column(n));
  }
  return cols;
}

nlohmann::json SweepSummary::to_json() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points) {
    nlohmann::json j = {{"dir", p.dir}, {"converged", p.converged}, {"calibrated", p.calibrated},
                        {"response", p.response ? nlohmann::json(*p.response) : nlohmann::json(nullptr)}, {"in_fit", p.in_fit}};
    for (const auto& f : number_fields)
      j[f.name] = f.count && std::isfinite(p.*f.member) ? nlohmann::json((long long)(p.*f.member)) : number_or_null(p.*f.member);
    for (const auto& f : flag_fields) j[f.name] = p.*f.member ? nlohmann::json(*(p.*f.member)) : nlohmann::json(nullptr);
    pts.push_back(std::move(j));
  }
  nlohmann::json per = nlohmann::json::array();
  for (const auto& s : per_force) {
    nlohmann::json j = {{"force", s.force}};
    for (const auto& [k, f] : s.fits) j[k] = f.to_json();
    if (!s.headline.empty()) {
      j["headline"] = nlohmann::json::object();
      for (const auto& [k, h] : s.headline) j["headline"][k] = h.to_json();
    }
    per.push_back(std::move(j));
  }
  nlohmann::json fj;
  for (const auto& [k, f] : fits) fj[k] = f.to_json();
  fj["per_force"] = per;
  {
    nlohmann::json c = {{"force_max", collapse.force_max}, {"x_group", collapse.x_group}, {"fits", nlohmann::json::object()},
                        {"windows", nlohmann::json::object()}, {"scatter", nlohmann::json::object()},
                        {"local_exponents", nlohmann::json::object()}};
    for (const auto& [k, f] : collapse.fits) c["fits"][k] = f.to_json();
    for (const auto& [k, f] : collapse.windows) c["windows"][k] = f.to_json();
    for (const auto& [k, v] : collapse.scatter) c["scatter"][k] = number_or_null(v);
    for (const auto& [k, list] : collapse.local) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& e : list)
        a.push_back({{"x_lo", e.x_lo}, {"x_hi", e.x_hi}, {"x_mid", e.x_mid}, {"exponent", number_or_null(e.exponent)},
                     {"error", number_or_null(e.error)}, {"points_lo", e.points_lo}, {"points_hi", e.points_hi}});
      c["local_exponents"][k] = a;
    }
    c["headline"] = nlohmann::json::object();
    for (const auto& [k, h] : collapse.headline) c["headline"][k] = h.to_json();
    fj["collapse"] = c;
  }
  fj["rules"] = {{"min_points", rules.min_points}, {"min_mu_ratio", rules.min_mu_ratio},
                 {"bootstrap_resamples", rules.bootstrap_resamples}, {"bootstrap_seed", rules.bootstrap_seed}};
  return {{"schema", schema}, {"points", pts}, {"fits", fj}, {"paper", {{"alpha", "0.5 +- 0.06"}, {"beta", "0.37 +- 0.07"}}},
          {"notes", notes}};
}

SweepSummary SweepSummary::from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + " is not a JSON object");
  if (!j.contains("schema") || !j["schema"].is_number_integer() || j["schema"].get<int>() != sweep_summary_schema)
    throw Error(where + (j.contains("schema") ? ": \"schema\" is " + j["schema"].dump() : std::string(" has no \"schema\"")) +
                ": it is not a sweep summary of schema " + std::to_string(sweep_summary_schema) +
                ", which this greenpack reads; run greenpack sweep on the directory again to remake it");
  const JsonReader r(j, where);
  SweepSummary s;
  for (const auto& pj : r.array("points")) {
    const JsonReader pr(pj, where + ": a point of \"points\"");
    SummaryPoint p;
    p.dir = pr.text("dir");
    p.converged = pr.flag("converged");
    p.calibrated = pr.flag("calibrated");
    if (!pj.contains("response") || !pj["response"].is_null()) p.response = pr.text("response");
    for (const auto& f : number_fields)
      p.*f.member = f.added_later && !pj.contains(f.name) ? NAN : pr.number_or_null(f.name).value_or(NAN);
    for (const auto& f : flag_fields)
      if (f.added_later && !pj.contains(f.name)) continue;
      else if (!pj.contains(f.name) || !pj[f.name].is_null()) p.*f.member = pr.flag(f.name);
    for (const auto& [k, v] : pr.object("in_fit").json().items())
      if (v.is_boolean()) p.in_fit[k] = v.get<bool>();
    s.points.push_back(std::move(p));
  }
  const JsonReader fr = r.object("fits");
  const std::vector<std::string> estimators = {"xi_mu", "xi_half", "xi_cross", "theta_mu", "theta_first"};
  for (const auto& sj : fr.array("per_force")) {
    const JsonReader sr(sj, where + ": a series of \"fits.per_force\"");
    SweepSummary::Series series{sr.number("force"), fits_of(sr, estimators), {}};
    if (sj.contains("headline"))  // added within schema 1
      for (const auto& [k, v] : sr.object("headline").json().items())
        series.headline[k] = HeadlineRecord::from_json(v, where + ": headline " + k + " of a series of \"fits.per_force\"");
    s.per_force.push_back(std::move(series));
  }
  s.fits = fits_of(fr, {"xi_mu_joint", "xi_half_joint", "xi_cross_joint", "theta_mu_all", "theta_first_all"});
  if (fr.json().contains("collapse")) {
    const JsonReader cr = fr.object("collapse");
    s.collapse.force_max = cr.number("force_max");
    s.collapse.x_group = cr.number("x_group");
    for (const auto& [k, v] : cr.object("fits").json().items()) s.collapse.fits[k] = FitRecord::from_json(v, where + ": fits.collapse.fits." + k);
    for (const auto& [k, v] : cr.object("windows").json().items())
      s.collapse.windows[k] = FitRecord::from_json(v, where + ": fits.collapse.windows." + k);
    for (const auto& [k, v] : cr.object("scatter").json().items()) s.collapse.scatter[k] = v.is_number() ? v.get<double>() : NAN;
    for (const auto& [k, v] : cr.object("local_exponents").json().items()) {
      auto& list = s.collapse.local[k];
      if (!v.is_array()) throw Error(where + ": fits.collapse.local_exponents." + k + " is not a list");
      for (const auto& e : v) {
        const JsonReader er(e, where + ": an entry of fits.collapse.local_exponents." + k);
        list.push_back({er.number("x_lo"), er.number("x_hi"), er.number("x_mid"), er.number_or_null("exponent").value_or(NAN),
                        er.number_or_null("error").value_or(NAN), int(er.integer("points_lo")), int(er.integer("points_hi"))});
      }
    }
    if (cr.json().contains("headline"))  // added within schema 1
      for (const auto& [k, v] : cr.object("headline").json().items())
        s.collapse.headline[k] = HeadlineRecord::from_json(v, where + ": fits.collapse.headline." + k);
  }
  const JsonReader rr = fr.object("rules");
  s.rules = {int(rr.integer("min_points")), int(rr.integer("bootstrap_resamples")), rr.number("min_mu_ratio"),
             (unsigned long long)rr.count("bootstrap_seed")};
  s.notes = r.text("notes");
  return s;
}

SweepSummary read_sweep_summary(const std::string& sweep_dir) {
  const std::string file = (std::filesystem::path(sweep_dir) / "summary.json").string();
  return SweepSummary::from_json(
      read_json_file(file, "sweep directory " + sweep_dir + " has no summary.json (run greenpack sweep on it first)"), file);
}

}  // namespace greenpack
