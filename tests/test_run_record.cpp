// The typed records: run.json (RunRecord) and summary.json (SweepSummary) read back exactly what
// they wrote, refuse records of another schema with a message that says what to do, and name the
// file and the key of anything else they reject.
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "helpers.hpp"
#include "io/json_file.hpp"
#include "records/run_record.hpp"
#include "records/summary_record.hpp"

using namespace greenpack;

namespace {

RunRecord sample_record() {
  RunRecord r;
  r.version = "0.2.0";
  r.point_hash = "abc123";
  r.config = {{"perturbation", {{"force", 0.05}}}, {"contact", {{"friction", 0.1}}}};
  r.converged = true;
  r.steps = 4200;
  r.swelling = 1.25e-3;
  r.cluster_size = 13;
  r.cluster_radius = 1.0000001;
  r.centre_id = 1234;
  r.apparent_force = 0.0501;
  r.apparent_force_target = 0.05;
  r.calibrated = true;
  r.hemisphere_force = {{2.5, 3.5}, {0.1, NAN}, {0.4, 0.41}};
  r.friction = 0.1;
  r.background_stress = -1e-5;
  r.particles = 32000;
  r.symmetry = "cubic";
  r.symmetry_order = 48;
  r.simulated_particles = 735;
  r.box_length = 28.26;
  r.contacts_initial = 192000;
  r.contacts_final = 191990;
  r.centre_position = {14.1, 14.2, 14.3};
  AnalysisRecord a;
  a.response = "twin-peak";
  a.xi_mu = 9.5, a.theta_mu = 21.0, a.theta_mu_left = -20.5, a.theta_mu_right = 21.5, a.theta_first = 23.0;
  a.xi_half = 9.1, a.xi_cross = 10.2, a.r_min = 3.0, a.scan_limit = 12.0, a.ell_mu = 0.12;
  a.box_limited = true, a.xi_estimators_disagree = true;
  a.dilatation_l2 = 0.07;
  a.layers = {{"top", 2.8}, {"bottom", 12.0}};
  a.detail = {{"settings", {{"angle_bin", 2.0}}}, {"files", {"analysis/shells.csv"}}};
  r.analysis = a;
  r.slid_contacts = 321;
  r.R_s = 7.5;
  r.calibration = {{1e-3, 0.04, 2000, true}, {1.25e-3, 0.0501, 2200, true}};
  r.swelling_guess = 1e-3;
  r.swelling_guess_source = "perturbation.swelling";
  r.relaxations = 2;
  r.threads = 2;
  r.timings = {{"total_s", 12.5}};
  r.files = {"log.txt"};
  return r;
}

}  // namespace

TEST(RunRecord, ReadsBackExactlyWhatItWrote) {
  const RunRecord r = sample_record();
  const nlohmann::json j = nlohmann::json::parse(r.to_json().dump());
  EXPECT_EQ(j["schema"], run_record_schema);
  const RunRecord back = RunRecord::from_json(j, "run.json");
  EXPECT_EQ(back.to_json(), j);
  ASSERT_TRUE(back.analysis);
  EXPECT_EQ(back.analysis->layers.size(), 2u);
  EXPECT_EQ(back.analysis->layers[1].name, "bottom");
  EXPECT_TRUE(std::isnan(back.hemisphere_force.force[1]));  // null in the file
  EXPECT_FALSE(back.R_s50);
  EXPECT_EQ(*back.R_s, 7.5);
  EXPECT_EQ(back.force_setting(), 0.05);
  // the headline values at the top level, as the sweep's readers of older tools expect them
  EXPECT_EQ(j["xi_mu"], 9.5);
  EXPECT_EQ(j["box_limited"], true);
  EXPECT_EQ(j["analysis"]["settings"]["angle_bin"], 2.0);
  // a failed run records only its failure
  RunRecord f;
  f.version = "0.2.0";
  f.error = RunFailure{"diverged", "NaN at step 10"};
  const RunRecord fb = RunRecord::from_json(nlohmann::json::parse(f.to_json().dump()), "run.json");
  ASSERT_TRUE(fb.error);
  EXPECT_EQ(fb.error->kind, "diverged");
  EXPECT_FALSE(f.to_json().contains("swelling"));
}

// A LAMMPS-engine record written before its sliding was marked "not recorded" holds a false 0
// slid contacts: read back, it is not recorded (and R_s with it)
TEST(RunRecord, AnOlderLammpsEngineRecordsZeroSlidIsReadAsNotRecorded) {
  RunRecord r = sample_record();
  r.config["engine"] = {{"name", "lammps"}};
  r.slid_contacts = 0;
  r.R_s = 3.5;
  const RunRecord back = RunRecord::from_json(nlohmann::json::parse(r.to_json().dump()), "run.json");
  EXPECT_FALSE(back.slid_contacts.has_value());
  EXPECT_FALSE(back.R_s.has_value());
  r.config["engine"] = {{"name", "native"}};
  const RunRecord native = RunRecord::from_json(nlohmann::json::parse(r.to_json().dump()), "run.json");
  ASSERT_TRUE(native.slid_contacts.has_value());
  EXPECT_EQ(*native.slid_contacts, 0u);
}

TEST(RunRecord, AnotherSchemaIsRefusedSayingWhatToDo) {
  nlohmann::json j = sample_record().to_json();
  j.erase("schema");
  try {
    RunRecord::from_json(j, "/x/run.json");
    FAIL() << "a record without a schema was read";
  } catch (const RunRecordSchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("/x/run.json has no \"schema\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run the point again"), std::string::npos) << e.what();
  }
  j["schema"] = run_record_schema + 1;
  EXPECT_THROW(RunRecord::from_json(j, "/x/run.json"), RunRecordSchemaError);
}

TEST(RunRecord, NamesTheFileAndTheKeyItRejects) {
  nlohmann::json j = sample_record().to_json();
  j["analysis"]["xi_mu"] = "long";
  try {
    RunRecord::from_json(j, "/x/run.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/x/run.json: \"analysis.xi_mu\" is missing or not a number");
  }
  j = sample_record().to_json();
  j["contacts"].erase("final");
  try {
    RunRecord::from_json(j, "/x/run.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/x/run.json: \"contacts.final\" is missing or not a count (an integer >= 0)");
  }
}

TEST(SweepSummary, ReadsBackExactlyWhatItWroteAndItsCsvMatchesItsJson) {
  SweepSummary s;
  SummaryPoint p;
  p.dir = "mu_0.1_F_0.05";
  p.friction = 0.1, p.force_target = 0.05, p.apparent_force = 0.0499, p.swelling = 1e-3, p.converged = true;
  p.response = "twin-peak";
  p.xi_mu = 9.5, p.xi_mu_over_L = 9.5 / 28.26, p.xi_half = 9, p.xi_cross = 10, p.theta_mu = 21, p.theta_first = 23, p.ell_mu = 0.1;
  p.fwhm_ratio = NAN, p.box_limited = false, p.spans_domain = false;
  p.slid_contacts = 12, p.R_s = NAN, p.R_s50 = NAN, p.dilatation_l2 = NAN, p.particles = 32000, p.relaxations = 2, p.wall_s = 3;
  p.in_fit = {{"xi_mu", true}};
  s.points = {p};
  FitRecord f;
  f.valid = true, f.joint = true, f.points = 5, f.mu_lo = 0.01, f.mu_hi = 0.2, f.exponent = 0.5, f.prefactor = 3;
  f.force_exponent = 0.4;
  s.fits["xi_mu_joint"] = f;
  FitRecord none;
  none.reason = "0 usable points";
  s.per_force = {{0.05, {{"xi_mu", none}}}};
  s.rules = {4, 1000, 3, 20240601};
  s.notes = "n";
  const nlohmann::json j = nlohmann::json::parse(s.to_json().dump());
  const SweepSummary back = SweepSummary::from_json(j, "summary.json");
  EXPECT_EQ(back.to_json(), j);
  EXPECT_TRUE(j["points"][0]["slid_contacts"].is_number_integer());
  EXPECT_TRUE(j["points"][0]["R_s"].is_null());
  EXPECT_TRUE(j["points"][0]["xi_half_box_limited"].is_null());
  // one CSV value per name, each the JSON's (flags 1/0, NaN for null)
  const auto cols = back.csv_values();
  ASSERT_EQ(cols.size(), SweepSummary::csv_names().size());
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const std::string& n = SweepSummary::csv_names()[k];
    const double v = cols[k][0];
    if (n == "twin_peak") EXPECT_EQ(v, 1) << n;
    else if (j["points"][0][n].is_null()) EXPECT_TRUE(std::isnan(v)) << n;
    else if (j["points"][0][n].is_boolean()) EXPECT_EQ(v, j["points"][0][n].get<bool>() ? 1 : 0) << n;
    else EXPECT_EQ(v, j["points"][0][n].get<double>()) << n;
  }
  // an older summary (no schema): remade by greenpack sweep, which the message says
  const std::string d = test::temp_dir("old_summary");
  nlohmann::json old = j;
  old.erase("schema");
  write_json_file(d + "/summary.json", old);
  try {
    read_sweep_summary(d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/summary.json has no \"schema\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run greenpack sweep on the directory again"), std::string::npos) << e.what();
  }
}
